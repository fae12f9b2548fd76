#include "engine/scene_graph_export.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

#include "engine/mapping_check.h"
#include "sim/region_codes.h"

namespace toponav::engine {
namespace {
using json = nlohmann::json;

const StepRecord& step_of(const Trace& t, int step) {
  if (step < 0 || step >= static_cast<int>(t.steps.size()))
    throw std::out_of_range("--step " + std::to_string(step) + ": the trace has steps 0 to " +
                            std::to_string(static_cast<int>(t.steps.size()) - 1));
  return t.steps[static_cast<size_t>(step)];
}

/// The classes of `p`, most probable first (at most `k`, each ≥ `min_p`).
std::vector<int> top_classes(const ClassDistribution& p, size_t k, double min_p = 0.0) {
  std::vector<int> idx(p.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return p[static_cast<size_t>(a)] > p[static_cast<size_t>(b)]; });
  std::vector<int> out;
  for (int i : idx)
    if (out.size() < k && p[static_cast<size_t>(i)] >= min_p) out.push_back(i);
  return out;
}

std::string code_of(int index) { return std::string(1, sim::kRegionCodes[static_cast<size_t>(index)].code); }
std::string name_of(int index) { return std::string(sim::kRegionCodes[static_cast<size_t>(index)].name); }

/// {code: p} for the classes with p ≥ 0.001 (the rest is rounding noise in a trace).
json dist_json(const ClassDistribution& p) {
  json j = json::object();
  for (size_t i = 0; i < p.size() && i < sim::kRegionCodes.size(); ++i)
    if (p[i] >= 1e-3) j[code_of(static_cast<int>(i))] = p[i];
  return j;
}

/// True region of each camera: the region the agent stood in at the step that added it.
std::map<int, int> camera_regions(const MappingCheck& m) {
  std::map<int, int> out;
  for (size_t c = 0; c < m.camera_region.size(); ++c)
    if (m.camera_region[c] >= 0) out[static_cast<int>(c)] = m.camera_region[c];
  return out;
}

std::string fmt(double v, const char* f = "%.2f") {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string dot_quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c == '\n' ? std::string("\\n") : std::string(1, c);
  }
  return q + "\"";
}

std::string top_label(const ClassDistribution& p, size_t k) {
  std::string s;
  for (int i : top_classes(p, k, 0.01)) s += "\n" + name_of(i) + " " + fmt(p[static_cast<size_t>(i)]);
  return s;
}

}  // namespace

std::string scene_graph_json(const Trace& t, int step) {
  const StepRecord& r = step_of(t, step);
  const SceneGraph& g = r.graph;
  const MappingCheck check = check_mapping(t.steps, static_cast<size_t>(step));
  const std::map<int, int> truth = camera_regions(check);
  json rooms = json::array();
  for (const RoomNode& room : g.rooms) {
    std::vector<int> regions;
    for (int c : room.cameras)
      if (auto it = truth.find(c); it != truth.end() && std::find(regions.begin(), regions.end(), it->second) == regions.end())
        regions.push_back(it->second);
    const auto top = top_classes(room.probs, 1);
    rooms.push_back({{"id", room.id},
                     {"cameras", room.cameras},
                     {"probs", dist_json(room.probs)},
                     {"top", top.empty() ? "" : code_of(top[0])},
                     {"current", room.id == r.room},
                     {"true_regions", regions},
                     {"wrong_merge", static_cast<bool>(check.room_merged[static_cast<size_t>(room.id)])},
                     {"split", static_cast<bool>(check.room_split[static_cast<size_t>(room.id)])}});
  }
  json cameras = json::array();
  for (const CameraNode& c : g.cameras) {
    const auto top = top_classes(c.probs, 1);
    cameras.push_back({{"id", c.id},
                       {"viewpoint", c.viewpoint_id},
                       {"room", c.room},
                       {"step", c.step},
                       {"position", {c.position.x(), c.position.y(), c.position.z()}},
                       {"probs", dist_json(c.probs)},
                       {"top", top.empty() ? "" : code_of(top[0])},
                       {"true_region", truth.count(c.id) ? json(truth.at(c.id)) : json(nullptr)},
                       {"misjoined", static_cast<bool>(check.camera_misjoined[static_cast<size_t>(c.id)])}});
  }
  json imagined = json::array();
  for (size_t i = 0; i < r.prediction.nodes.size(); ++i) {
    const ImaginedNode& n = r.prediction.nodes[i];
    const auto top = top_classes(n.probs, 1);
    json node = {{"id", "i" + std::to_string(i)}, {"probs", dist_json(n.probs)}, {"top", top.empty() ? "" : code_of(top[0])}};
    if (n.true_region >= 0) node["true_region"] = n.true_region;  // G* only
    imagined.push_back(std::move(node));
  }
  auto end_name = [&](size_t k) { return k == 0 ? "room " + std::to_string(r.room) : "i" + std::to_string(k - 1); };
  json imagined_edges = json::array();
  for (size_t i = 1; i < r.prediction.edge_probs.size(); ++i)
    for (size_t j = 0; j < r.prediction.edge_probs[i].size(); ++j)
      imagined_edges.push_back({{"from", end_name(j)}, {"to", end_name(i)}, {"p", r.prediction.edge_probs[i][j]}});
  json room_edges = json::array(), camera_edges = json::array();
  for (const auto& [a, b] : g.room_edges) room_edges.push_back({a, b});
  for (const auto& [a, b] : g.camera_edges) camera_edges.push_back({a, b});
  const char goal = t.episode.goal_region_label;
  const json j = {{"building", t.building},
                  {"instr_id", t.instr_id},
                  {"agent", t.agent},
                  {"step", step},
                  {"viewpoint", r.viewpoint},
                  {"goal", goal ? std::string(1, goal) : ""},
                  {"goal_name", goal ? std::string(sim::region_code_name(goal)) : ""},
                  {"current_room", r.room},
                  {"current_camera", r.camera},
                  {"rooms", rooms},
                  {"cameras", cameras},
                  {"room_edges", room_edges},
                  {"camera_edges", camera_edges},
                  {"prediction_source", r.prediction.source},
                  {"imagined", imagined},
                  {"imagined_edges", imagined_edges},
                  {"true_region", r.truth.region}};
  return j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string scene_graph_dot(const Trace& t, int step) {
  const StepRecord& r = step_of(t, step);
  const SceneGraph& g = r.graph;
  const MappingCheck check = check_mapping(t.steps, static_cast<size_t>(step));
  const std::map<int, int> truth = camera_regions(check);
  const char goal = t.episode.goal_region_label;
  std::string d = "graph scene {\n";
  d += "  label=" + dot_quote(t.instr_id + " step " + std::to_string(step) + " (" + t.agent + "), goal: " +
                              (goal ? std::string(sim::region_code_name(goal)) : std::string("-"))) +
       ";\n  labelloc=t;\n  node [fontname=\"DejaVu Sans\", fontsize=10];\n";
  d += "  building [shape=house, label=" + dot_quote("building " + t.building) + "];\n";
  for (const RoomNode& room : g.rooms) {
    std::string label = "room " + std::to_string(room.id) + top_label(room.probs, 2);
    const bool current = room.id == r.room, merged = check.room_merged[static_cast<size_t>(room.id)],
               split = check.room_split[static_cast<size_t>(room.id)];
    if (merged) label += "\nWRONG MERGE";
    if (split) label += "\nSPLIT";
    d += "  r" + std::to_string(room.id) + " [shape=box" + std::string(current ? ", penwidth=3" : "") +
         std::string(merged || split ? ", color=red, fontcolor=red" : "") +
         ", label=" + dot_quote(label) + "];\n";
    d += "  building -- r" + std::to_string(room.id) + " [style=dotted];\n";
  }
  for (const CameraNode& c : g.cameras) {
    std::string label = "c" + std::to_string(c.id) + " " + c.viewpoint_id.substr(0, 8);  // full id in the tooltip
    if (auto it = truth.find(c.id); it != truth.end()) label += "\ntrue region " + std::to_string(it->second);
    d += "  c" + std::to_string(c.id) + " [shape=ellipse, fontsize=8" +
         std::string(check.camera_misjoined[static_cast<size_t>(c.id)] ? ", color=red" : "") + ", label=" + dot_quote(label) +
         ", tooltip=" + dot_quote(c.viewpoint_id) + "];\n";
    d += "  r" + std::to_string(c.room) + " -- c" + std::to_string(c.id) + " [style=dotted];\n";
  }
  for (const auto& [a, b] : g.room_edges) d += "  r" + std::to_string(a) + " -- r" + std::to_string(b) + " [penwidth=2];\n";
  for (const auto& [a, b] : g.camera_edges) d += "  c" + std::to_string(a) + " -- c" + std::to_string(b) + ";\n";
  for (size_t i = 0; i < r.prediction.nodes.size(); ++i)
    d += "  i" + std::to_string(i) + " [shape=box, style=dashed, label=" +
         dot_quote("imagined " + std::to_string(i) + top_label(r.prediction.nodes[i].probs, 3)) + "];\n";
  auto end_name = [&](size_t k) { return k == 0 ? "r" + std::to_string(r.room) : "i" + std::to_string(k - 1); };
  for (size_t i = 1; i < r.prediction.edge_probs.size(); ++i)
    for (size_t j = 0; j < r.prediction.edge_probs[i].size(); ++j) {
      const double p = r.prediction.edge_probs[i][j];
      if (p < 0.05 || (j == 0 && r.room < 0)) continue;
      d += "  " + end_name(j) + " -- " + end_name(i) + " [style=dashed, label=" + dot_quote(fmt(p)) + "];\n";
    }
  return d + "}\n";
}

}  // namespace toponav::engine
