#include "engine/agent.h"

#include "engine/episode_generator.h"

#include <algorithm>

#include "sim/error.h"
#include "sim/region_codes.h"
#include "sim/rng.h"

namespace toponav::engine {

AgentModules AgentModules::resolve(const AgentSpec& spec, std::shared_ptr<const TypeMarkovTable> markov,
                                   std::shared_ptr<const Perception> learned) {
  AgentModules m;
  if (spec.perception_oracle) {
    m.perception = make_ground_truth_perception();
  } else if (spec.perception_noisy || spec.random) {
    m.perception = make_noisy_oracle_perception();
  } else {
    if (!learned)
      throw sim::Error("--agent", "'" + spec.str() +
                                      "' uses the learned perception, but none is loaded (resources/models/room_classifier.tnw "
                                      "and same_room.tnw); P~ selects the noisy oracle, P* ground truth");
    m.perception = std::move(learned);
  }
  if (spec.subgoal) {
    if (spec.subgoal_oracle) {
      m.predictor = make_oracle_predictor();
    } else {
      if (!markov) throw sim::Error("--agent", "G needs the type-Markov table (resources/type_markov.json)");
      m.predictor = make_type_markov_predictor(*markov);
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
  s["perception"] = perception->name();
  s["localisation"] = perception->name();
  s["prediction"] = predictor ? predictor->name() : "none";
  s["navigation"] = "heuristic (docs/engine.md)";
  s["rules"] = std::string(spec.stop_rule ? "P" : "") + (spec.map_rule ? (spec.stop_rule ? ",M" : "M") : "");
  return s;
}

std::vector<int> success_viewpoints(const sim::Building& b, const Episode& e,
                                    const std::vector<std::vector<int>>& visible) {
  if (!e.obj_id) return viewpoints_of_type(b.nav, e.goal_region_label);
  return object_success_viewpoints(b.nav, sim::viewpoints_seeing(visible, *e.obj_id));
}

Agent::Agent(const sim::Simulator& world, const Episode& episode, size_t instruction, AgentConfig config,
             AgentModules modules)
    : building_(world.building_ptr()), config_(std::move(config)), modules_(std::move(modules)), sim_(world) {
  const sim::Building& b = *building_;
  if ((config_.spec.needs_pixels() || modules_.perception->needs_pixels()) && !b.has_geometry())
    throw sim::Error(b.id, "agent '" + config_.spec.str() +
                               "' needs panoramas (its perception is the learned one: neither P* nor P~); this building is graph-only");
  instr_id_ = episode.instr_id(instruction);
  episode_seed_ = sim::hash64(std::to_string(config_.seed) + "/" + instr_id_);
  random_state_ = episode_seed_;
  goal_ = episode.goal_region_label;
  goal_object_ = episode.obj_id;
  goal_object_class_ = episode.goal_object_class;
  if (goal_object_) {
    for (const auto& o : b.objects)
      if (o.id == *goal_object_) {
        if (goal_object_class_.empty()) goal_object_class_ = o.cls;
        if (!goal_) goal_ = b.region_code(o.region);
      }
  }
  if (!sim::region_code_index(goal_)) throw sim::Error(instr_id_, "episode has no known goal room type");
  const std::vector<int> targets = success_viewpoints(b, episode, sim_.visibility());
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
  for (int v : trajectory_) ids.push_back(building_->nav.viewpoints[static_cast<size_t>(v)].id);
  return ids;
}

StepRecord Agent::step(const std::optional<std::string>& forced) {
  if (done_) throw sim::Error(instr_id_, "step after the episode ended");
  const sim::Building& b = *building_;
  const sim::Observation& obs = sim_.current();
  const int vp = obs.viewpoint_index;
  StepRecord rec;
  rec.step = steps_;
  rec.viewpoint = obs.viewpoint;
  rec.viewpoint_index = vp;
  rec.position = obs.position;
  rec.heading = obs.heading;
  rec.elevation = obs.elevation;

  // perceive & map: a camera node per viewpoint, placed by the same-room scores
  int cam = graph_.camera_at(vp);
  if (cam < 0) {
    ClassDistribution probs = modules_.perception->classify(b, vp, episode_seed_);
    std::vector<int> others;
    for (const CameraNode& c : graph_.cameras) others.push_back(c.viewpoint);
    const std::vector<double> scores = modules_.perception->same_room(b, vp, others, episode_seed_);
    int room = -1;
    double best = 0.5;
    for (size_t i = 0; i < scores.size(); ++i) {
      rec.same_room.push_back({graph_.cameras[i].id, scores[i]});
      if (scores[i] > best) best = scores[i], room = graph_.cameras[i].room;
    }
    cam = graph_.add_camera(vp, obs.viewpoint, obs.position, std::move(probs), room, steps_);
    rec.new_camera = true;
  }
  if (prev_camera_ >= 0 && prev_camera_ != cam) graph_.connect(prev_camera_, cam);
  prev_camera_ = cam;
  rec.camera = cam;
  rec.room = graph_.cameras[cam].room;
  rec.perception = graph_.cameras[cam].probs;
  rec.graph = graph_;

  std::vector<int> known;
  for (const sim::Candidate& c : obs.candidates) {
    CandidateRecord cr;
    cr.viewpoint = c.viewpoint;
    cr.index = c.index;
    cr.heading = c.heading;
    cr.rel_heading = c.rel_heading;
    cr.elevation = c.elevation;
    cr.distance = c.distance;
    if (!config_.spec.random) cr.view = modules_.perception->classify_view(b, vp, c.index, episode_seed_);
    rec.candidates.push_back(std::move(cr));
    known.push_back(c.index);
  }
  map_.neighbours[vp] = known;
  bool goal_object_visible = false;
  for (const sim::VisibleObject& o : obs.objects) {
    rec.objects.push_back({o.id, o.cls, o.heading, o.distance});
    goal_object_visible = goal_object_visible || o.cls == goal_object_class_;
  }

  // predict
  if (modules_.predictor) {
    PredictionInput in;
    in.current_room = graph_.rooms[rec.room].probs;
    in.goal = goal_;
    in.building = &b;
    in.viewpoint = vp;
    in.goal_next_hop = &to_goal_->next_hop;
    rec.prediction = modules_.predictor->predict(in);
  }

  // navigate
  NavigatorInput nin;
  nin.spec = &config_.spec;
  nin.weights = &config_.weights;
  nin.goal = goal_;
  nin.top_k = config_.top_k;
  nin.object_goal = goal_object_.has_value();
  nin.goal_object_visible = goal_object_visible;
  nin.map = &map_;
  nin.graph = &b.nav;
  nin.viewpoint = vp;
  int chosen = navigate(rec, nin);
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
    if (chosen == -2) throw sim::Error(instr_id_, "forced action " + *forced + " is not a candidate of " + obs.viewpoint);
    rec.forced = true;
  }
  rec.chosen = chosen;

  // teacher and ground truth
  const DistanceField& f = *to_goal_;
  rec.teacher = f.distance[vp] == 0.0 || f.next_hop[vp] < 0 ? "" : b.nav.viewpoints[f.next_hop[vp]].id;
  rec.truth.region = b.nav.viewpoints[vp].region_index;
  rec.truth.type = b.nav.viewpoints[vp].region_code;
  rec.truth.distance_to_goal = f.distance[vp];
  for (int v = vp; v >= 0; v = f.next_hop[v]) {
    const int r = b.nav.viewpoints[v].region_index;
    if (r != rec.truth.region) {
      rec.truth.next_region = r;
      break;
    }
    if (f.distance[v] == 0.0) break;
  }

  // act
  if (chosen < 0) {
    if (goal_object_) {  // ground: the nearest visible object of the goal class, else the nearest
      const ObjectRecord* pick = nullptr;
      for (const ObjectRecord& o : rec.objects) {
        const bool better = !pick || (o.cls == goal_object_class_) > (pick->cls == goal_object_class_) ||
                            ((o.cls == goal_object_class_) == (pick->cls == goal_object_class_) && o.distance < pick->distance);
        if (better) pick = &o;
      }
      if (pick) grounded_ = pick->id;
      rec.grounded_object = grounded_;
    }
    sim_.step(sim::Action::stop());
    stopped_ = done_ = true;
  } else {
    const sim::Observation& next = sim_.step(sim::Action::move_to(rec.candidates[chosen].viewpoint));
    trajectory_.push_back(next.viewpoint_index);
    headings_.push_back(next.heading);
    map_.visits[next.viewpoint_index]++;
    ++steps_;
    if (steps_ >= config_.max_steps) done_ = true;
  }
  return rec;
}

}  // namespace toponav::engine
