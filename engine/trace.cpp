#include "sim/json_file.h"
#include "engine/trace.h"

#include "engine/hindsight.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/output_path.h"
#include "sim/bounds.h"
#include "sim/error.h"
#include "sim/region_codes.h"

namespace toponav::engine {
namespace {

using nlohmann::json;
constexpr int N = sim::kNumRegionCodes;

json dist_json(const ClassDistribution& p) {
  json j = json::object();
  for (size_t k = 0; k < p.size(); ++k)
    if (p[k] > 0) j[std::string(1, sim::kRegionCodes[k].code)] = trace_round(p[k]);
  return j;
}

ClassDistribution dist_from(const json& j) {
  if (j.is_null()) return {};
  ClassDistribution p(N, 0.0);
  for (const auto& [code, v] : j.items()) {
    const auto i = sim::region_code_index(code);
    if (!i) throw std::runtime_error("unknown region code '" + code + "'");
    p[*i] = v.get<double>();
    if (!(p[*i] >= 0.0 && p[*i] <= 1.0)) throw std::runtime_error("probability of '" + code + "' is not in [0, 1]");
  }
  return p;
}

/// A length or coordinate a trace holds: finite and within 1e6 (m, radians).
double bounded(const json& j, const char* what) {
  const double v = j.get<double>();
  if (!(std::abs(v) <= sim::kMaxCoordinate)) throw std::runtime_error(std::string(what) + " is not a finite number within 1e6");
  return v;
}

json vec3(const Eigen::Vector3d& v) { return {trace_round(v.x()), trace_round(v.y()), trace_round(v.z())}; }
Eigen::Vector3d vec3_from(const json& j) { return {bounded(j.at(0), "a position"), bounded(j.at(1), "a position"), bounded(j.at(2), "a position")}; }

json step_json(const StepRecord& r, size_t cameras_before) {
  json rooms = json::array();
  for (const RoomNode& room : r.graph.rooms)
    rooms.push_back({{"id", room.id}, {"cameras", room.cameras}, {"probs", dist_json(room.probs)}});
  json new_cams = json::array();
  for (size_t i = cameras_before; i < r.graph.cameras.size(); ++i) {
    const CameraNode& c = r.graph.cameras[i];
    new_cams.push_back({{"id", c.id}, {"viewpoint", c.viewpoint}, {"viewpoint_id", c.viewpoint_id},
                        {"position", vec3(c.position)}, {"probs", dist_json(c.probs)}, {"room", c.room},
                        {"step", c.step}});
  }
  json nodes = json::array();
  for (const ImaginedNode& n : r.prediction.nodes)
    nodes.push_back({{"probs", dist_json(n.probs)}, {"true_region", n.true_region}});
  json edges = json::array();
  for (const auto& row : r.prediction.edge_probs) {
    json jr = json::array();
    for (double e : row) jr.push_back(trace_round(e));
    edges.push_back(jr);
  }
  auto terms_json = [](const std::vector<std::pair<std::string, double>>& terms) {
    json t = json::array();
    for (const auto& [name, v] : terms) t.push_back({name, trace_round(v)});
    return t;
  };
  json cands = json::array();
  for (const CandidateRecord& c : r.candidates)
    cands.push_back({{"terms", terms_json(c.terms)}, {"viewpoint", c.viewpoint}, {"index", c.index}, {"heading", trace_round(c.heading)},
                     {"rel_heading", trace_round(c.rel_heading)}, {"elevation", trace_round(c.elevation)},
                     {"distance", trace_round(c.distance)}, {"view", c.view.empty() ? json() : dist_json(c.view)},
                     {"visited", c.visited}, {"progress", trace_round(c.progress)},
                     {"logit", trace_round(c.logit)}, {"prob", trace_round(c.prob)}, {"masked", c.masked},
                     {"mask_rule", c.mask_rule}});
  json objs = json::array();
  for (const ObjectRecord& o : r.objects)
    objs.push_back({{"id", o.id}, {"class", o.cls}, {"heading", trace_round(o.heading)},
                    {"distance", trace_round(o.distance)}});
  json same = json::array();
  for (const auto& [cam, s] : r.same_room) same.push_back({cam, trace_round(s)});
  json room_scores = json::array();
  for (const auto& [room, s] : r.room_scores) room_scores.push_back({room, trace_round(s)});
  json j = {
      {"step", r.step},
      {"viewpoint", r.viewpoint},
      {"viewpoint_index", r.viewpoint_index},
      {"position", vec3(r.position)},
      {"heading", trace_round(r.heading)},
      {"elevation", trace_round(r.elevation)},
      {"perception", dist_json(r.perception)},
      {"new_camera", r.new_camera},
      {"same_room", same},
      {"room_scores", room_scores},
      {"camera", r.camera},
      {"room", r.room},
      {"graph", {{"rooms", rooms}, {"room_edges", r.graph.room_edges}, {"camera_edges", r.graph.camera_edges},
                 {"new_cameras", new_cams}}},
      {"prediction", {{"source", r.prediction.source}, {"nodes", nodes}, {"edge_probs", edges}}},
      {"candidates", cands},
      {"stop", {{"logit", trace_round(r.stop_logit)}, {"prob", trace_round(r.stop_prob)},
                {"masked", r.stop_masked}, {"mask_rule", r.stop_mask_rule}, {"terms", terms_json(r.stop_terms)}}},
      {"chosen", r.chosen},
      {"forced", r.forced},
      {"teacher", r.teacher},
      {"objects", objs},
      {"grounded_object", r.grounded_object ? json(*r.grounded_object) : json()},
      {"truth", {{"region", r.truth.region},
                 {"type", r.truth.type ? std::string(1, r.truth.type) : std::string()},
                 {"distance_to_goal", std::isfinite(r.truth.distance_to_goal) ? json(trace_round(r.truth.distance_to_goal)) : json()},
                 {"next_region", r.truth.next_region}}},
  };
  if (!r.view_evidence.empty()) j["view_evidence"] = dist_json(r.view_evidence);
  return j;
}

std::vector<std::pair<std::string, double>> terms_from(const json& t) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& e : t) {
    const double v = e.at(1).get<double>();
    if (!std::isfinite(v)) throw std::runtime_error("a non-finite score term");
    out.push_back({e.at(0).get<std::string>(), v});
  }
  return out;
}

StepRecord step_from(const json& j, SceneGraph& graph) {
  StepRecord r;
  r.step = j.at("step").get<int>();
  r.viewpoint = j.at("viewpoint").get<std::string>();
  r.viewpoint_index = j.at("viewpoint_index").get<int>();
  r.position = vec3_from(j.at("position"));
  r.heading = bounded(j.at("heading"), "the heading");
  r.elevation = bounded(j.at("elevation"), "the elevation");
  r.perception = dist_from(j.at("perception"));
  if (j.contains("view_evidence")) r.view_evidence = dist_from(j.at("view_evidence"));  // only at new cameras with views
  r.new_camera = j.at("new_camera").get<bool>();
  for (const auto& s : j.at("same_room")) r.same_room.push_back({s.at(0).get<int>(), s.at(1).get<double>()});
  if (j.contains("room_scores"))  // traces written before the room-level rule lack it
    for (const auto& s : j.at("room_scores")) r.room_scores.push_back({s.at(0).get<int>(), s.at(1).get<double>()});
  r.camera = j.at("camera").get<int>();
  r.room = j.at("room").get<int>();
  const json& g = j.at("graph");
  for (const auto& c : g.at("new_cameras")) {
    CameraNode cam;
    cam.id = c.at("id").get<int>();
    cam.viewpoint = c.at("viewpoint").get<int>();
    cam.viewpoint_id = c.at("viewpoint_id").get<std::string>();
    cam.position = vec3_from(c.at("position"));
    cam.probs = dist_from(c.at("probs"));
    cam.room = c.at("room").get<int>();
    cam.step = c.at("step").get<int>();
    if (cam.id != static_cast<int>(graph.cameras.size())) throw std::runtime_error("camera ids out of order");
    graph.cameras.push_back(cam);
  }
  graph.rooms.clear();
  for (const auto& jr : g.at("rooms")) {
    RoomNode room;
    room.id = jr.at("id").get<int>();
    room.cameras = jr.at("cameras").get<std::vector<int>>();
    room.probs = dist_from(jr.at("probs"));
    room.log_probs.assign(N, 0.0);
    for (int c : room.cameras) {
      if (c < 0 || c >= static_cast<int>(graph.cameras.size())) throw std::runtime_error("room names an unknown camera");
      for (int k = 0; k < N; ++k) room.log_probs[k] += std::log(std::max(graph.cameras[c].probs[k], 1e-12));
    }
    graph.rooms.push_back(room);
  }
  graph.room_edges = g.at("room_edges").get<std::vector<std::pair<int, int>>>();
  graph.camera_edges = g.at("camera_edges").get<std::vector<std::pair<int, int>>>();
  // every index a panel or an export follows must name a node of this graph
  const int rooms = static_cast<int>(graph.rooms.size()), cameras = static_cast<int>(graph.cameras.size());
  for (int i = 0; i < rooms; ++i)
    if (graph.rooms[static_cast<size_t>(i)].id != i) throw std::runtime_error("room ids out of order");
  for (const CameraNode& c : graph.cameras)
    if (c.room < 0 || c.room >= rooms) throw std::runtime_error("camera " + std::to_string(c.id) + " names an unknown room");
  auto check_edges = [](const std::vector<std::pair<int, int>>& edges, int n, const char* what) {
    for (const auto& [a, b] : edges)
      if (a < 0 || b < 0 || a >= n || b >= n || a == b)
        throw std::runtime_error(std::string(what) + " (" + std::to_string(a) + ", " + std::to_string(b) +
                                 ") names an unknown node");
  };
  check_edges(graph.room_edges, rooms, "room edge");
  check_edges(graph.camera_edges, cameras, "camera edge");
  if (r.camera < -1 || r.camera >= cameras || r.room < -1 || r.room >= rooms)
    throw std::runtime_error("the step's camera or room names an unknown node");
  r.graph = graph;
  const json& p = j.at("prediction");
  r.prediction.source = p.at("source").get<std::string>();
  for (const auto& n : p.at("nodes")) r.prediction.nodes.push_back({dist_from(n.at("probs")), n.at("true_region").get<int>()});
  r.prediction.edge_probs = p.at("edge_probs").get<std::vector<std::vector<double>>>();
  if (r.prediction.edge_probs.size() > r.prediction.nodes.size() + 1)
    throw std::runtime_error("more imagined edge rows than imagined nodes");
  for (size_t i = 0; i < r.prediction.edge_probs.size(); ++i)
    if (r.prediction.edge_probs[i].size() > i) throw std::runtime_error("imagined edge row " + std::to_string(i) + " is too long");
  for (size_t i = 0; i < r.prediction.edge_probs.size(); ++i)
    for (double v : r.prediction.edge_probs[i])
      if (!(v >= 0.0 && v <= 1.0)) throw std::runtime_error("an imagined edge probability is not in [0, 1]");
  for (const auto& c : j.at("candidates")) {
    CandidateRecord cr;
    cr.viewpoint = c.at("viewpoint").get<std::string>();
    cr.index = c.at("index").get<int>();
    if (cr.index < 0) throw std::runtime_error("a candidate's index is negative");
    cr.heading = bounded(c.at("heading"), "a candidate's heading");
    cr.rel_heading = bounded(c.at("rel_heading"), "a candidate's heading");
    cr.elevation = bounded(c.at("elevation"), "a candidate's elevation");
    cr.distance = bounded(c.at("distance"), "a candidate's distance");
    cr.view = dist_from(c.at("view"));
    cr.visited = c.at("visited").get<bool>();
    cr.progress = c.at("progress").get<double>();
    cr.logit = c.at("logit").get<double>();
    cr.prob = c.at("prob").get<double>();
    if (!(cr.prob >= 0.0 && cr.prob <= 1.0)) throw std::runtime_error("a candidate's probability is not in [0, 1]");
    cr.masked = c.at("masked").get<bool>();
    cr.mask_rule = c.at("mask_rule").get<std::string>();
    if (c.contains("terms")) cr.terms = terms_from(c.at("terms"));  // traces before the split lack them
    r.candidates.push_back(cr);
  }
  const json& s = j.at("stop");
  r.stop_logit = s.at("logit").get<double>();
  r.stop_prob = s.at("prob").get<double>();
  r.stop_masked = s.at("masked").get<bool>();
  r.stop_mask_rule = s.at("mask_rule").get<std::string>();
  if (s.contains("terms")) r.stop_terms = terms_from(s.at("terms"));
  r.chosen = j.at("chosen").get<int>();
  if (r.chosen < -1 || r.chosen >= static_cast<int>(r.candidates.size())) throw std::runtime_error("chosen names no candidate");
  r.forced = j.at("forced").get<bool>();
  r.teacher = j.at("teacher").get<std::string>();
  for (const auto& o : j.at("objects"))
    r.objects.push_back({o.at("id").get<int>(), o.at("class").get<std::string>(), o.at("heading").get<double>(),
                         o.at("distance").get<double>()});
  if (!j.at("grounded_object").is_null()) r.grounded_object = j.at("grounded_object").get<int>();
  const json& t = j.at("truth");
  r.truth.region = t.at("region").get<int>();
  const std::string type = t.at("type").get<std::string>();
  r.truth.type = type.empty() ? 0 : type[0];
  r.truth.distance_to_goal = t.at("distance_to_goal").is_null() ? INFINITY : t.at("distance_to_goal").get<double>();
  r.truth.next_region = t.at("next_region").get<int>();
  return r;
}

}  // namespace

double trace_round(double x) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5g", x);
  return std::strtod(buf, nullptr);
}

std::string trace_json(const Trace& t) {
  json steps = json::array();
  size_t cams = 0;
  for (const StepRecord& r : t.steps) {
    steps.push_back(step_json(r, cams));
    cams = r.graph.cameras.size();
  }
  const Episode& e = t.episode;
  json ep = {{"scan", e.scan}, {"path_id", e.path_id}, {"path", e.path}, {"heading", e.heading},
             {"instructions", e.instructions},
             {"goal_region_label", e.goal_region_label ? std::string(1, e.goal_region_label) : std::string()},
             {"goal_object_class", e.goal_object_class}};
  if (e.obj_id) ep["objId"] = *e.obj_id;
  const json j = {{"format", "toponav-trace"},
                  {"version", kTraceVersion},
                  {"buildings_root", t.buildings_root},
                  {"building", t.building},
                  {"instr_id", t.instr_id},
                  {"instruction", t.instruction},
                  {"episode", ep},
                  {"agent", {{"spec", t.agent}, {"slots", t.slots}, {"max_steps", t.max_steps},
                             {"top_k", t.top_k}, {"view_evidence", t.view_evidence}, {"seed", t.seed}}},
                  {"render", {{"width", t.pano_width}, {"height", t.pano_height}}},
                  {"steps", steps},
                  {"trajectory", t.trajectory},
                  {"stopped", t.stopped},
                  {"grounded_object", t.grounded_object ? json(*t.grounded_object) : json()},
                  {"prediction_next_room_accuracy",
                   t.prediction_next_room_accuracy ? json(*t.prediction_next_room_accuracy) : json()}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string trace_buildings_root(const std::filesystem::path& buildings_root) {
  // "val/" and "val" are one folder: the same string, so a --resume given either writes the same traces
  return toponav::without_trailing_slash(std::filesystem::absolute(buildings_root).lexically_normal()).string();
}

Trace trace_header(const std::filesystem::path& buildings_root, const Episode& episode, size_t instruction,
                   const AgentConfig& config, std::map<std::string, std::string> slots) {
  Trace t;
  t.buildings_root = trace_buildings_root(buildings_root);
  t.building = episode.scan;
  t.instr_id = episode.instr_id(instruction);
  t.instruction = instruction < episode.instructions.size() ? episode.instructions[instruction] : "";
  t.episode = episode;
  t.agent = config.spec.str();
  t.slots = std::move(slots);
  t.max_steps = config.max_steps;
  t.top_k = config.top_k;
  t.view_evidence = config.view_evidence;
  t.seed = config.seed;
  t.pano_width = config.pano_width;
  t.pano_height = config.pano_height;
  return t;
}

void record_result(Trace& t, const Agent& agent) {
  t.trajectory = agent.trajectory_ids();
  t.stopped = agent.stopped();
  t.grounded_object = agent.grounded_object();
  t.prediction_next_room_accuracy = next_room_accuracy(t.steps);
}

void save_trace(const Trace& t, const std::filesystem::path& file) {
  toponav::write_file_atomically(file, trace_json(t));
}

Trace load_entry_trace(const std::filesystem::path& file, const std::string& instr_id) {
  Trace t = load_trace(file);
  if (t.instr_id != instr_id)
    throw sim::Error(file.string(), "the trace of \"" + t.instr_id + "\", not of \"" + instr_id + "\"");
  return t;
}

void check_trace_of(const Trace& t, const sim::Building& b, const std::string& where) {
  if (t.building != b.id) throw sim::Error(where, "a trace of building " + t.building + ", not of " + b.id);
  const auto known = [&](const std::string& v, const std::string& what) {
    if (!b.nav.find(v)) throw sim::Error(where, what + " " + v + " is not a viewpoint of building " + b.id);
  };
  for (const std::string& v : t.trajectory) known(v, "trajectory viewpoint");
  for (const StepRecord& r : t.steps) {
    const std::string at = "step " + std::to_string(r.step) + ": ";
    known(r.viewpoint, at + "viewpoint");
    if (*b.nav.find(r.viewpoint) != r.viewpoint_index)
      throw sim::Error(where, at + "viewpoint_index " + std::to_string(r.viewpoint_index) + " is not viewpoint " + r.viewpoint + "'s");
    for (const CandidateRecord& c : r.candidates) known(c.viewpoint, at + "candidate");
    for (const CameraNode& c : r.graph.cameras) known(c.viewpoint_id, at + "camera");
  }
}

Trace load_trace(const std::filesystem::path& file) {
  const json j = sim::read_json_file(file);
  if (!j.is_object() || j.value("format", "") != "toponav-trace") throw sim::Error(file.string(), "not a toponav trace");
  if (j.value("version", 0) != kTraceVersion)
    throw sim::Error(file.string(), "unsupported trace version " + std::to_string(j.value("version", 0)));
  Trace t;
  try {
    t.buildings_root = j.at("buildings_root").get<std::string>();
    t.building = j.at("building").get<std::string>();
    t.instr_id = j.at("instr_id").get<std::string>();
    t.instruction = j.at("instruction").get<std::string>();
    const json& e = j.at("episode");
    t.episode.scan = e.at("scan").get<std::string>();
    t.episode.path_id = e.at("path_id").get<std::string>();
    t.episode.path = e.at("path").get<std::vector<std::string>>();
    t.episode.heading = e.at("heading").get<double>();
    t.episode.instructions = e.at("instructions").get<std::vector<std::string>>();
    const std::string g = e.at("goal_region_label").get<std::string>();
    t.episode.goal_region_label = g.empty() ? 0 : g[0];
    t.episode.goal_object_class = e.value("goal_object_class", "");
    if (e.contains("objId")) t.episode.obj_id = e.at("objId").get<int>();
    const json& a = j.at("agent");
    t.agent = a.at("spec").get<std::string>();
    t.slots = a.at("slots").get<std::map<std::string, std::string>>();
    t.max_steps = a.at("max_steps").get<int>();
    t.top_k = a.at("top_k").get<int>();
    // traces written before the views were fused lack it: their cameras were the panorama's alone
    if (a.contains("view_evidence") && !a.at("view_evidence").is_number())
      throw std::runtime_error("agent.view_evidence is not a number");
    t.view_evidence = a.contains("view_evidence") ? a.at("view_evidence").get<double>() : 0.0;
    if (!(t.view_evidence >= 0.0 && t.view_evidence <= kMaxViewEvidence))
      throw std::runtime_error("agent.view_evidence is not a number in [0, " + std::to_string(static_cast<int>(kMaxViewEvidence)) + "]");
    t.seed = a.at("seed").get<uint64_t>();
    t.pano_width = j.at("render").at("width").get<int>();
    t.pano_height = j.at("render").at("height").get<int>();
    if (t.building.empty() || t.building == "." || t.building == ".." || t.building.find_first_of("/\\") != std::string::npos)
      throw std::runtime_error("building \"" + t.building + "\" is not a building folder's name");
    if (!(std::abs(t.episode.heading) <= sim::kMaxAngle)) throw std::runtime_error("the episode's heading is not a finite number within 1e6");
    if (t.pano_width < 1 || t.pano_width > 16384 || t.pano_height < 1 || t.pano_height > 16384)
      throw std::runtime_error("render size " + std::to_string(t.pano_width) + "x" + std::to_string(t.pano_height) +
                               " is outside 1..16384");
    SceneGraph graph;
    for (const auto& s : j.at("steps")) {
      t.steps.push_back(step_from(s, graph));
      if (t.steps.back().step != static_cast<int>(t.steps.size()) - 1)
        throw std::runtime_error("step " + std::to_string(t.steps.size() - 1) + " says it is step " + std::to_string(t.steps.back().step));
    }
    if (t.steps.empty()) throw std::runtime_error("it holds no steps");
    t.trajectory = j.at("trajectory").get<std::vector<std::string>>();
    t.stopped = j.at("stopped").get<bool>();
    if (!j.at("grounded_object").is_null()) t.grounded_object = j.at("grounded_object").get<int>();
    if (j.contains("prediction_next_room_accuracy") && !j.at("prediction_next_room_accuracy").is_null())
      t.prediction_next_room_accuracy = j.at("prediction_next_room_accuracy").get<double>();
  } catch (const json::exception& e) {
    throw sim::Error(file.string(), "bad trace: " + sim::json_problem(e));
  } catch (const std::runtime_error& e) {
    throw sim::Error(file.string(), std::string("bad trace: ") + e.what());
  }
  return t;
}

}  // namespace toponav::engine
