#include "engine/agent.h"

#include "engine/geodesic.h"

#include "engine/episode_generator.h"

#include <algorithm>
#include <cmath>

#include "sim/error.h"
#include "sim/region_codes.h"
#include "sim/rng.h"

namespace toponav::engine {

AgentModules AgentModules::resolve(const AgentSpec& spec, std::shared_ptr<const Predictor> predictor,
                                   std::shared_ptr<const Perception> learned) {
  AgentModules m;
  if (spec.perception_oracle) {
    m.perception_oracle = make_ground_truth_perception();
  } else if (spec.perception_noisy || spec.random) {
    m.perception_oracle = make_noisy_oracle_perception();
  } else {
    if (!learned)
      throw sim::Error("--agent", "'" + spec.str() +
                                      "' uses the learned perception, but none is loaded (resources/models/room_classifier.tnw "
                                      "and same_room.tnw); P~ selects the noisy oracle, P* ground truth");
    m.perception = std::move(learned);
  }
  if (spec.subgoal) {
    if (spec.subgoal_oracle) {
      m.predictor_oracle = make_oracle_predictor();
    } else {
      if (!predictor)
        throw sim::Error("--agent", "G needs a graph predictor (resources/models/predictor.tnw, or --predictor FILE)");
      m.predictor = std::move(predictor);
    }
  }
  return m;
}

std::map<std::string, std::string> AgentModules::slot_names(const AgentSpec& spec) const {
  std::map<std::string, std::string> s;
  s["agent"] = spec.str();
  if (spec.random) {
    s["navigation"] = "random (uniform over candidates and STOP)";
    return s;
  }
  s["perception"] = perception_name();
  s["localisation"] = perception_name();
  s["prediction"] = predictor_name();
  s["navigation"] = navigator.net ? navigator.name : "heuristic (docs/engine.md)";
  s["rules"] = std::string(spec.stop_rule ? "P" : "") + (spec.map_rule ? (spec.stop_rule ? ",M" : "M") : "");
  return s;
}

std::vector<int> success_viewpoints(const sim::Building& b, const Episode& e,
                                    const std::vector<std::vector<int>>& visible) {
  if (!e.obj_id) return viewpoints_of_type(b.nav, e.goal_region_label);
  return object_success_viewpoints(b.nav, sim::viewpoints_seeing(visible, *e.obj_id));
}

namespace {

/// The episode's target object in `b` (object goals), or null.
const sim::Object* target_object(const sim::Building& b, const Episode& e) {
  if (!e.obj_id) return nullptr;
  const auto it = std::find_if(b.objects.begin(), b.objects.end(), [&](const sim::Object& o) { return o.id == *e.obj_id; });
  return it == b.objects.end() ? nullptr : &*it;
}

}  // namespace

void check_episode(const sim::Building& b, const Episode& e, const std::vector<std::vector<int>>& visible) {
  const std::string where = "episode " + e.path_id;
  if (e.path.empty()) throw sim::Error(where, "has an empty path (no start viewpoint)");
  if (!b.nav.find(e.start())) throw sim::Error(where, "start viewpoint " + e.start() + " is not in building " + b.id);
  if (!b.nav.viewpoints[static_cast<size_t>(*b.nav.find(e.start()))].included)
    throw sim::Error(where, "start viewpoint " + e.start() + " is excluded from building " + b.id + "'s navigation graph (included: false)");
  // the rest of the path is the reference's: traces draw it, so it is the building's too
  for (size_t i = 1; i < e.path.size(); ++i)
    if (!b.nav.find(e.path[i]))
      throw sim::Error(where, "path viewpoint " + std::to_string(i) + " (" + e.path[i] + ") is not in building " + b.id);
  if (!std::isfinite(e.heading)) throw sim::Error(where, "heading is not a finite number");
  if (e.obj_id && !target_object(b, e))
    throw sim::Error(where, "target object " + std::to_string(*e.obj_id) + " is not in building " + b.id);
  const char goal = goal_type(b, e);
  if (!sim::region_code_index(goal)) throw sim::Error(where, "has no known goal room type");
  const std::vector<int> success = success_viewpoints(b, e, visible);
  if (success.empty()) throw sim::Error(where, std::string("goal '") + goal + "' has no viewpoint in building " + b.id);
  // a goal no path reaches makes the entry's nav error (and the run's mean) undefined
  if (shortest_path(b.nav, *b.nav.find(e.start()), success).empty())
    throw sim::Error(where, std::string("goal '") + goal + "' cannot be reached from start viewpoint " + e.start() +
                                " in building " + b.id);
  // the path is a walk, as DESIGN's trajectories: each hop repeats a viewpoint or follows a navigable
  // edge (the debugger draws the path as the reference route; a jump through a wall was drawn as walked)
  for (size_t i = 1; i < e.path.size(); ++i) {
    const int u = *b.nav.find(e.path[i - 1]), v = *b.nav.find(e.path[i]);
    const std::vector<int> nb = b.nav.neighbours(u);
    if (v != u && std::find(nb.begin(), nb.end(), v) == nb.end())
      throw sim::Error(where, "path viewpoints " + std::to_string(i - 1) + " and " + std::to_string(i) + " (" + e.path[i - 1] +
                                  ", " + e.path[i] + ") are not joined by a navigable edge of building " + b.id);
  }
}

sim::SimulatorConfig agent_simulator_config(const AgentSpec& spec, const AgentModules& modules) {
  sim::SimulatorConfig sc;
  sc.render = false;
  sc.world_panorama = modules.perception && modules.perception->needs_pixels() && !spec.random;
  if (sc.world_panorama) std::tie(sc.world_pano_width, sc.world_pano_height) = modules.perception->panorama_size();
  sc.render_config.threads = 1;
  sc.cache_bytes = 0;  // the learned perception remembers each viewpoint; a panorama cache would only hold memory
  return sc;
}

Agent::Agent(const sim::Simulator& world, std::shared_ptr<const GroundTruth> truth, const Episode& episode,
             size_t instruction, AgentConfig config, AgentModules modules)
    : truth_(std::move(truth)), config_(std::move(config)), modules_(std::move(modules)), sim_(world) {
  if (!truth_ || &truth_->building() != &world.building())
    throw sim::Error(world.building().id, "the agent's ground truth is not of its simulator's building");
  const sim::Building& b = truth_->building();
  const bool pixels = config_.spec.needs_pixels() || (modules_.perception && modules_.perception->needs_pixels());
  if (pixels && !b.has_geometry())
    throw sim::Error(b.id, "agent '" + config_.spec.str() +
                               "' needs panoramas (its perception is the learned one: neither P* nor P~); this building is graph-only");
  if (modules_.perception && modules_.perception->needs_pixels() && !sim_.config().world_panorama)
    throw sim::Error(b.id, "the learned perception needs the simulator's world-aligned panorama (SimulatorConfig::world_panorama)");
  instr_id_ = episode.instr_id(instruction);
  episode_seed_ = sim::hash64(std::to_string(config_.seed) + "/" + instr_id_);
  random_state_ = episode_seed_;
  goal_ = goal_type(b, episode);  // engine/metrics.h: its label, or the target's region type
  goal_object_ = episode.obj_id;
  goal_object_class_ = episode.goal_object_class;
  if (const sim::Object* o = target_object(b, episode); o && goal_object_class_.empty()) goal_object_class_ = o->cls;
  if (!sim::region_code_index(goal_)) throw sim::Error(instr_id_, "episode has no known goal room type");
  const std::vector<int> targets = success_viewpoints(b, episode, truth_->visible_objects());
  if (targets.empty())
    throw sim::Error(instr_id_, std::string("goal '") + goal_ + "' has no viewpoint in building " + b.id);
  to_goal_ = std::make_shared<const DistanceField>(distance_field(b.nav, targets));
  const sim::Observation o = sim_.reset({episode.start(), episode.heading});
  trajectory_.push_back(o.viewpoint_index);
  headings_.push_back(o.heading);
  map_.visits[o.viewpoint_index] = 1;
}

std::vector<std::string> Agent::trajectory_ids() const {
  std::vector<std::string> ids;
  for (int v : trajectory_) ids.push_back(truth_->nav().viewpoints[static_cast<size_t>(v)].id);
  return ids;
}

OracleQuery Agent::oracle_query() const {
  return {truth_.get(), sim_.current().viewpoint_index, to_goal_.get(), episode_seed_};
}

// Perceive & map: a camera node per viewpoint (learned perception: the classifier's distribution
// times the views towards the viewpoint seen before, ^view_evidence), joining the best-scoring room when its score
// exceeds kSameRoomThreshold (the learned slot scores rooms; an oracle's room scores its best camera).
void Agent::perceive_and_map(const sim::Observation& obs, StepRecord& rec) {
  const int vp = obs.viewpoint_index;
  int cam = graph_.camera_at(vp);
  if (cam < 0) {
    CameraPercept percept;
    std::vector<double> scores;
    if (modules_.perception) {
      percept = modules_.perception->perceive(obs);
      // the views towards this viewpoint seen from earlier places: a second look at its room
      if (const auto it = views_towards_.find(vp); it != views_towards_.end()) {
        rec.view_evidence = it->second.distribution();
        percept.probs = fuse_view_evidence(percept.probs, it->second, config_.view_evidence);
      }
      std::vector<CameraMemory> earlier;
      for (size_t i = 0; i < graph_.cameras.size(); ++i)
        earlier.push_back({graph_.cameras[i].position, &camera_features_[i], &camera_appearance_[i]});
      scores = modules_.perception->same_room({obs.position, &percept.feature, &percept.appearance}, earlier);
    } else {
      const OracleQuery q = oracle_query();
      percept.probs = modules_.perception_oracle->classify(q);
      std::vector<int> others;
      for (const CameraNode& c : graph_.cameras) others.push_back(c.viewpoint);
      scores = modules_.perception_oracle->same_room(q, others);
    }
    for (size_t i = 0; i < scores.size(); ++i) rec.same_room.push_back({graph_.cameras[i].id, scores[i]});
    // Each slot scores the rooms (Perception / OraclePerception::room_scores); the best above the
    // threshold is joined.
    std::vector<RoomMemory> rooms(graph_.rooms.size());
    for (size_t r = 0; r < rooms.size(); ++r) rooms[r].probs = &graph_.rooms[r].probs;
    for (size_t i = 0; i < scores.size(); ++i) rooms[static_cast<size_t>(graph_.cameras[i].room)].camera_scores.push_back(scores[i]);
    const std::vector<double> room_score = modules_.perception ? modules_.perception->room_scores(percept.probs, rooms)
                                                               : modules_.perception_oracle->room_scores(rooms);
    int room = -1;
    double best = kSameRoomThreshold;
    for (size_t r = 0; r < room_score.size(); ++r) {
      rec.room_scores.push_back({graph_.rooms[r].id, room_score[r]});
      if (room_score[r] > best) best = room_score[r], room = graph_.rooms[r].id;
    }
    cam = graph_.add_camera(vp, obs.viewpoint, obs.position, std::move(percept.probs), room, steps_);
    camera_features_.push_back(std::move(percept.feature));
    camera_appearance_.push_back(std::move(percept.appearance));
    rec.new_camera = true;
  }
  if (prev_camera_ >= 0 && prev_camera_ != cam) graph_.connect(prev_camera_, cam);
  prev_camera_ = cam;
  rec.camera = cam;
  rec.room = graph_.cameras[cam].room;
  rec.perception = graph_.cameras[cam].probs;
  rec.graph = graph_;
}

// The candidates as observed, each with the perception of the view towards it.
void Agent::view_candidates(const sim::Observation& obs, StepRecord& rec) {
  const OracleQuery q = oracle_query();
  for (const sim::Candidate& c : obs.candidates) {
    CandidateRecord cr;
    cr.viewpoint = c.viewpoint;
    cr.index = c.index;
    cr.heading = c.heading;
    cr.rel_heading = c.rel_heading;
    cr.elevation = c.elevation;
    cr.distance = c.distance;
    if (!config_.spec.random)
      cr.view = modules_.perception ? modules_.perception->view(obs, c) : modules_.perception_oracle->classify_view(q, c.index);
    if (modules_.perception && !cr.view.empty() && views_seen_.insert({obs.viewpoint_index, c.index}).second)
      views_towards_[c.index].add(cr.view);
    rec.candidates.push_back(std::move(cr));
  }
  map_.observe(obs);
  for (const sim::VisibleObject& o : obs.objects) rec.objects.push_back({o.id, o.cls, o.heading, o.distance});
}

void Agent::predict(StepRecord& rec) const {
  if (!modules_.has_predictor()) return;
  PredictionInput in;
  in.graph = &graph_;
  in.current_room = rec.room;
  in.goal = goal_;
  rec.prediction = modules_.predictor ? modules_.predictor->predict(in) : modules_.predictor_oracle->predict(in, oracle_query());
}

// Navigate: the heuristic's choice (or the random agent's draw), unless the user forced one.
int Agent::choose(StepRecord& rec, bool goal_object_visible, const std::optional<std::string>& forced) {
  NavigatorInput nin;
  nin.spec = &config_.spec;
  nin.weights = &config_.weights;
  nin.goal = goal_;
  nin.top_k = config_.top_k;
  nin.object_goal = goal_object_.has_value();
  nin.goal_object_visible = goal_object_visible;
  nin.map = &map_;
  nin.viewpoint = rec.viewpoint_index;
  int chosen;
  if (modules_.navigator.net && !config_.spec.random) {
    score_heuristic(rec, nin);  // visited and map progress: features of the learned rows
    score_learned(rec, nin, *modules_.navigator.net, nav_, config_.max_steps);
    chosen = apply_rules(rec, nin, sample_ ? sample_() : -1.0);
  } else {
    chosen = navigate(rec, nin);
  }
  if (config_.spec.random) {
    sim::Rng rng(random_state_);
    const int pick = rng.range(0, static_cast<int>(rec.candidates.size()));
    random_state_ = rng.next();
    chosen = pick == static_cast<int>(rec.candidates.size()) ? -1 : pick;
  }
  if (forced) {
    chosen = -2;
    if (forced->empty()) chosen = -1;
    for (size_t i = 0; i < rec.candidates.size(); ++i)
      if (rec.candidates[i].viewpoint == *forced) chosen = static_cast<int>(i);
    if (chosen == -2) throw sim::Error(instr_id_, "forced action " + *forced + " is not a candidate of " + rec.viewpoint);
    rec.forced = true;
  }
  return chosen;
}

// The teacher's action and the ground truth a debugger shows (never read by the agent).
void Agent::record_truth(StepRecord& rec) const {
  const sim::NavGraph& g = truth_->nav();
  const int vp = rec.viewpoint_index;
  const DistanceField& f = *to_goal_;
  rec.teacher = f.distance[vp] == 0.0 || f.next_hop[vp] < 0 ? "" : g.viewpoints[f.next_hop[vp]].id;
  rec.truth.region = g.viewpoints[vp].region_index;
  rec.truth.type = g.viewpoints[vp].region_code;
  rec.truth.distance_to_goal = f.distance[vp];
  for (int v = vp; v >= 0; v = f.next_hop[v]) {
    const int r = g.viewpoints[v].region_index;
    if (r != rec.truth.region) {
      rec.truth.next_region = r;
      break;
    }
    if (f.distance[v] == 0.0) break;
  }
}

// Grounding: the nearest visible object of the goal class, else the nearest object (none when
// nothing is visible).
void Agent::ground(const std::vector<ObjectRecord>& objects) {
  const ObjectRecord* pick = nullptr;
  for (const ObjectRecord& o : objects) {
    const bool better = !pick || (o.cls == goal_object_class_) > (pick->cls == goal_object_class_) ||
                        ((o.cls == goal_object_class_) == (pick->cls == goal_object_class_) && o.distance < pick->distance);
    if (better) pick = &o;
  }
  grounded_ = pick ? std::optional<int>(pick->id) : std::nullopt;
}

void Agent::act(StepRecord& rec) {
  if (rec.chosen < 0) {
    if (goal_object_) {
      ground(rec.objects);
      rec.grounded_object = grounded_;
    }
    sim_.step(sim::Action::stop());
    stopped_ = done_ = true;
  } else {
    const sim::Observation& next = sim_.step(sim::Action::move_to(rec.candidates[rec.chosen].viewpoint));
    trajectory_.push_back(next.viewpoint_index);
    headings_.push_back(next.heading);
    map_.visits[next.viewpoint_index]++;
    ++steps_;
    if (steps_ >= config_.max_steps) {
      done_ = true;
      if (goal_object_) {  // out of steps: the episode still names an object, from where it ended
        std::vector<ObjectRecord> seen;
        for (const sim::VisibleObject& o : next.objects) seen.push_back({o.id, o.cls, o.heading, o.distance});
        ground(seen);
        rec.grounded_object = grounded_;
      }
    }
  }
}

StepRecord Agent::step(const std::optional<std::string>& forced) {
  if (done_) throw sim::Error(instr_id_, "step after the episode ended");
  const sim::Observation& obs = sim_.current();  // valid until act() moves the agent
  StepRecord rec;
  rec.step = steps_;
  rec.viewpoint = obs.viewpoint;
  rec.viewpoint_index = obs.viewpoint_index;
  rec.position = obs.position;
  rec.heading = obs.heading;
  rec.elevation = obs.elevation;
  perceive_and_map(obs, rec);
  view_candidates(obs, rec);
  bool goal_object_visible = false;
  for (const ObjectRecord& o : rec.objects) goal_object_visible = goal_object_visible || o.cls == goal_object_class_;
  predict(rec);
  rec.chosen = choose(rec, goal_object_visible, forced);
  if (modules_.navigator.net) remember_action(nav_, rec);
  record_truth(rec);
  act(rec);
  return rec;
}

}  // namespace toponav::engine
