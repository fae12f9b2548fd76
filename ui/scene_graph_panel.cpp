#include "ui/scene_graph_panel.h"

#include "engine/hindsight.h"
#include "engine/mapping_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/region_codes.h"
#include "ui/draw_util.h"

namespace toponav::ui {
namespace {

char code_of(int class_index) { return sim::kRegionCodes[static_cast<size_t>(class_index)].code; }

/// Most likely class (index) and its probability; (-1, 0) for an empty distribution.
std::pair<int, double> best(const engine::ClassDistribution& p) {
  const auto t = top_k(p, 1);
  return t.empty() ? std::pair<int, double>{-1, 0.0} : t.front();
}

/// A room edge as an arc above the row, so edges between distant rooms don't run through others.
void arc(ImDrawList* dl, ImVec2 a, ImVec2 b, float r, ImU32 col, float thickness, bool dashed) {
  const float span = std::fabs(b.x - a.x);
  const float lift = std::min(60.0f, 8.0f + span * 0.25f);
  const ImVec2 p0{a.x, a.y - r}, p3{b.x, b.y - r};
  const ImVec2 p1{a.x, a.y - r - lift}, p2{b.x, b.y - r - lift};
  if (!dashed) {
    dl->AddBezierCubic(p0, p1, p2, p3, col, thickness, 24);
    return;
  }
  ImVec2 prev = p0;
  for (int i = 1; i <= 24; ++i) {
    const float t = i / 24.0f, u = 1 - t;
    const ImVec2 q{u * u * u * p0.x + 3 * u * u * t * p1.x + 3 * u * t * t * p2.x + t * t * t * p3.x,
                   u * u * u * p0.y + 3 * u * u * t * p1.y + 3 * u * t * t * p2.y + t * t * t * p3.y};
    if (i % 2) dl->AddLine(prev, q, col, thickness);
    prev = q;
  }
}

}  // namespace

SceneGraphLayout scene_graph_layout(const engine::StepRecord& r, const PanelRect& panel) {
  SceneGraphLayout l;
  const PanelRect c = content_rect(panel);
  const size_t nr = r.graph.rooms.size(), ni = r.prediction.nodes.size();
  // rows: building, mapped rooms, imagined rooms (their own row: each needs room for its top-3
  // lines), cameras
  l.building = {c.x + c.w / 2, c.y + 12};
  l.rooms_y = std::floor(c.y + c.h * 0.26f);
  l.imagined_y = std::floor(c.y + c.h * 0.54f);
  l.cameras_y = std::floor(c.y + c.h * 0.84f);
  const float slot = c.w / static_cast<float>(std::max<size_t>(1, nr));
  l.room_radius = std::floor(std::clamp(slot / 2 - 4, 5.0f, 15.0f));
  for (size_t i = 0; i < nr; ++i) l.rooms.push_back({std::floor(c.x + slot * (i + 0.5f)), l.rooms_y});
  const float islot = c.w / static_cast<float>(std::max<size_t>(1, ni));
  for (size_t i = 0; i < ni; ++i) l.imagined.push_back({std::floor(c.x + islot * (i + 0.5f)), l.imagined_y});
  // cameras: spread under their room within its slot, wrapping to a second row when crowded
  l.cameras.resize(r.graph.cameras.size());
  for (size_t i = 0; i < nr; ++i) {
    const auto& cams = r.graph.rooms[i].cameras;
    const float spacing = std::min(12.0f, (slot - 4) / std::max<size_t>(1, cams.size()));
    const int per_row = std::max(1, static_cast<int>((slot - 4) / 7));
    const bool wrap = spacing < 7.0f;
    for (size_t j = 0; j < cams.size(); ++j) {
      const int cam = cams[j];
      if (cam < 0 || cam >= static_cast<int>(l.cameras.size())) continue;
      float x, y = l.cameras_y;
      if (!wrap) {
        x = l.rooms[i].x + (static_cast<float>(j) - (cams.size() - 1) / 2.0f) * spacing;
      } else {
        const int row = static_cast<int>(j) / per_row, col = static_cast<int>(j) % per_row;
        const int in_row = std::min<int>(per_row, static_cast<int>(cams.size()) - row * per_row);
        x = l.rooms[i].x + (col - (in_row - 1) / 2.0f) * 7.0f;
        y += row * 9.0f;
      }
      l.cameras[static_cast<size_t>(cam)] = {x, y};
    }
  }
  l.camera_radius = 3.5f;
  return l;
}

namespace {

/// What every part of the panel draws with.
struct GraphCanvas {
  const engine::StepRecord& r;
  const SceneGraphLayout& l;
  ImDrawList* dl;
  const engine::MappingCheck& truth;        //!< the room level against the trace's ground truth
  const std::vector<engine::StepRecord>& steps;
  /// "region 7 (bedroom)" for camera `c`, from the truth of the step that added it.
  std::string camera_truth(size_t c) const {
    if (c >= truth.camera_region.size() || truth.camera_region[c] < 0) return "true region unknown";
    const int s = r.graph.cameras[c].step;
    const char type = s >= 0 && static_cast<size_t>(s) < steps.size() ? steps[static_cast<size_t>(s)].truth.type : 0;
    return "true region " + std::to_string(truth.camera_region[c]) + " (" + code_name(type) + ")";
  }
  /// Whether the mouse is within `rad` of `p` over this panel.
  bool hovered(ImVec2 p, float rad) const {
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const float dx = mouse.x - p.x, dy = mouse.y - p.y;
    return ImGui::IsWindowHovered() && dx * dx + dy * dy <= rad * rad;
  }
};

bool valid_index(int i, size_t n) { return i >= 0 && i < static_cast<int>(n); }

/// "\n  kitchen 0.712" lines of the top three classes.
std::string top3_lines(const engine::ClassDistribution& p) {
  std::string tip;
  for (const auto& [k, q] : top_k(p, 3)) {
    char line[64];
    std::snprintf(line, sizeof line, "\n  %s %.3f", std::string(sim::kRegionCodes[k].name).c_str(), q);
    tip += line;
  }
  return tip;
}

/// The building (top level), composition edges down to rooms and cameras, camera hops and the
/// traversability arcs between rooms.
void draw_structure(const GraphCanvas& g, const std::string& building) {
  const engine::StepRecord& r = g.r;
  const SceneGraphLayout& l = g.l;
  ImDrawList* dl = g.dl;
  const std::string bname = "building " + building;
  const ImVec2 bs = ImGui::CalcTextSize(bname.c_str());
  for (const ImVec2& p : l.rooms) dl->AddLine({l.building.x, l.building.y + 8}, {p.x, p.y - l.room_radius}, IM_COL32(80, 82, 88, 255), 1.0f);
  dl->AddRectFilled({l.building.x - bs.x / 2 - 6, l.building.y - 8}, {l.building.x + bs.x / 2 + 6, l.building.y + 8},
                    IM_COL32(70, 72, 80, 255), 4.0f);
  text_at(dl, {l.building.x - bs.x / 2, l.building.y - 7}, u32(kTitleText), bname);
  for (size_t i = 0; i < r.graph.cameras.size(); ++i) {
    const int room = r.graph.cameras[i].room;
    if (valid_index(room, l.rooms.size()))
      dl->AddLine({l.rooms[room].x, l.rooms_y + l.room_radius}, l.cameras[i], IM_COL32(80, 82, 88, 255), 1.0f);
  }
  for (const auto& [a, b] : r.graph.camera_edges)
    if (valid_index(a, l.cameras.size()) && valid_index(b, l.cameras.size()))
      dl->AddLine(l.cameras[a], l.cameras[b], IM_COL32(150, 150, 160, 140), 1.0f);
  for (const auto& [a, b] : r.graph.room_edges)
    if (valid_index(a, l.rooms.size()) && valid_index(b, l.rooms.size()))
      arc(dl, l.rooms[a], l.rooms[b], l.room_radius, IM_COL32(200, 200, 210, 220), 1.5f, false);
}

/// Prediction edges over [current room, imagined 0, 1, ...]: consecutive ones straight with their
/// probability, the rest as arcs below the imagined row.
void draw_prediction_edges(const GraphCanvas& g) {
  const engine::StepRecord& r = g.r;
  const SceneGraphLayout& l = g.l;
  ImDrawList* dl = g.dl;
  const ImVec2 cur = valid_index(r.room, l.rooms.size()) ? l.rooms[r.room] : l.building;
  auto node_pos = [&](size_t k) { return k == 0 ? cur : l.imagined[k - 1]; };
  for (size_t i = 1; i < r.prediction.edge_probs.size() && i <= l.imagined.size(); ++i)
    for (size_t j = 0; j < i && j < r.prediction.edge_probs[i].size(); ++j) {
      const double p = r.prediction.edge_probs[i][j];
      if (p < 0.05) continue;
      const ImU32 col = IM_COL32(255, 214, 0, static_cast<int>(80 + 175 * p));
      const ImVec2 a = node_pos(j), b = node_pos(i);
      ImVec2 mid{(a.x + b.x) / 2, (a.y + b.y) / 2};
      const bool straight = j + 1 == i || j == 0;
      if (straight) {
        const float dx = b.x - a.x, dy = b.y - a.y, len = std::max(1.0f, std::sqrt(dx * dx + dy * dy));
        const float rr = l.room_radius + 2;
        dashed_line(dl, {a.x + dx / len * rr, a.y + dy / len * rr}, {b.x - dx / len * rr, b.y - dy / len * rr}, col, 1.5f, 4.0f);
        char t[16];
        std::snprintf(t, sizeof t, "%.2f", p);
        const ImVec2 ts = ImGui::CalcTextSize(t);
        // beside the edge's middle, else further along it
        place_label(dl, {{mid.x - ts.x / 2, mid.y - 16}, {mid.x + 4, mid.y - 7}, {mid.x - ts.x - 4, mid.y - 7},
                         {mid.x - ts.x / 2, mid.y + 2}, {(mid.x + b.x) / 2 + 4, (mid.y + b.y) / 2 - 7}},
                    u32(kHighlight), t);
      } else {
        const float lift = std::min(30.0f, 6.0f + std::fabs(b.x - a.x) * 0.15f);
        dl->AddBezierCubic({a.x, a.y + l.room_radius}, {a.x, a.y + l.room_radius + lift}, {b.x, b.y + l.room_radius + lift},
                           {b.x, b.y + l.room_radius}, col, 1.0f, 20);
      }
    }
}

/// Mapped rooms: coloured by their most likely type, the current one ringed.
void draw_rooms(const GraphCanvas& g) {
  const engine::StepRecord& r = g.r;
  const SceneGraphLayout& l = g.l;
  ImDrawList* dl = g.dl;
  for (size_t i = 0; i < l.rooms.size(); ++i) {
    const auto& room = r.graph.rooms[i];
    const auto [ci, p] = best(room.probs);
    const char code = ci >= 0 ? code_of(ci) : 0;
    const Rgb col = region_code_color(code);
    const ImVec2 c = l.rooms[i];
    dl->AddCircleFilled(c, l.room_radius, u32(col), 28);
    if (static_cast<int>(i) == r.room) dl->AddCircle(c, l.room_radius + 3, u32(kHighlight), 28, 3.0f);
    const bool merged = i < g.truth.room_merged.size() && g.truth.room_merged[i];
    const bool split = i < g.truth.room_split.size() && g.truth.room_split[i];
    if (merged) dl->AddCircle(c, l.room_radius + 6, u32(kWrong), 28, 2.5f);
    else if (split) dashed_circle(dl, c, l.room_radius + 6, u32(kSplit), 2.5f, 10);
    text_at(dl, {c.x - 3, c.y - 7}, u32(text_color_on(col)), std::string(1, code ? code : '?'));
    char t[16];
    std::snprintf(t, sizeof t, "%.2f", p);
    const ImVec2 ts = ImGui::CalcTextSize(t);
    if (l.room_radius >= 9)
      place_label(dl, {{c.x - ts.x / 2, c.y + l.room_radius + 3}, {c.x + l.room_radius + 2, c.y + 2}, {c.x - l.room_radius - ts.x - 2, c.y + 2}},
                  u32(kDimText), t);
    if (g.hovered(c, l.room_radius)) {
      std::string tip = "room " + std::to_string(i) + ", " + std::to_string(room.cameras.size()) +
                        (room.cameras.size() == 1 ? " camera" : " cameras") + top3_lines(room.probs);
      if (merged) tip += "\nWRONG MERGE: its cameras are in different true rooms";
      if (split) tip += "\nSPLIT: another room node holds the same true room";
      ImGui::SetTooltip("%s", tip.c_str());
    }
  }
}

void draw_cameras(const GraphCanvas& g) {
  const engine::StepRecord& r = g.r;
  const SceneGraphLayout& l = g.l;
  ImDrawList* dl = g.dl;
  for (size_t i = 0; i < l.cameras.size(); ++i) {
    const auto [ci, p] = best(r.graph.cameras[i].probs);
    const ImVec2 c = l.cameras[i];
    dl->AddCircleFilled(c, l.camera_radius, u32(region_code_color(ci >= 0 ? code_of(ci) : 0)), 12);
    // its true region (ground truth of the trace): a ring in that region's id colour
    if (i < g.truth.camera_region.size() && g.truth.camera_region[i] >= 0)
      dl->AddCircle(c, l.camera_radius + 1.0f, u32(id_color(g.truth.camera_region[i])), 12, 1.5f);
    const bool misjoined = i < g.truth.camera_misjoined.size() && g.truth.camera_misjoined[i];
    if (misjoined) {
      const float k = l.camera_radius + 2.0f;
      dl->AddLine({c.x - k, c.y - k}, {c.x + k, c.y + k}, u32(kWrong), 2.0f);
      dl->AddLine({c.x - k, c.y + k}, {c.x + k, c.y - k}, u32(kWrong), 2.0f);
    }
    if (static_cast<int>(i) == r.camera) dl->AddCircle(c, l.camera_radius + 3.5f, u32(kHighlight), 12, 2.0f);
    if (g.hovered(c, l.camera_radius + 2))
      ImGui::SetTooltip("camera %zu at %s (step %d)\nroom %d, sees %s %.2f\n%s%s", i, r.graph.cameras[i].viewpoint_id.c_str(),
                        r.graph.cameras[i].step, r.graph.cameras[i].room, code_name(ci >= 0 ? code_of(ci) : 0).c_str(), p,
                        g.camera_truth(i).c_str(), misjoined ? "\nWRONG MERGE: joined a room of another true region" : "");
  }
}

/// Imagined rooms: dashed, translucent, with their top-3 classes.
void draw_imagined(const GraphCanvas& g) {
  const engine::StepRecord& r = g.r;
  const SceneGraphLayout& l = g.l;
  ImDrawList* dl = g.dl;
  for (size_t i = 0; i < l.imagined.size(); ++i) {
    const auto& node = r.prediction.nodes[i];
    const auto [ci, p] = best(node.probs);
    const Rgb col = region_code_color(ci >= 0 ? code_of(ci) : 0);
    const ImVec2 c = l.imagined[i];
    dl->AddCircleFilled(c, l.room_radius, u32(col, 60), 28);
    dashed_circle(dl, c, l.room_radius, u32(col), 2.0f);
    text_at(dl, {c.x - 3, c.y - 7}, u32(kTitleText), std::string(1, ci >= 0 ? code_of(ci) : '?'));
    std::string lines;
    for (const auto& [k, q] : top_k(node.probs, 3)) {
      char t[32];
      std::snprintf(t, sizeof t, "%c %.2f", code_of(k), q);
      lines += (lines.empty() ? "" : "\n") + std::string(t);
    }
    const ImVec2 ts = ImGui::CalcTextSize(lines.c_str());
    place_label(dl, {{c.x - ts.x / 2, c.y + l.room_radius + 3}, {c.x + l.room_radius + 3, c.y - ts.y / 2},
                     {c.x - l.room_radius - ts.x - 3, c.y - ts.y / 2}},
                u32(kDimText), lines);
    if (g.hovered(c, l.room_radius)) {
      std::string tip = "imagined room " + std::to_string(i) + (i == 0 ? " (subgoal)" : "") + top3_lines(node.probs);
      if (node.true_region >= 0) tip += "\n  stands for region " + std::to_string(node.true_region);
      ImGui::SetTooltip("%s", tip.c_str());
    }
  }
}

/// Hindsight at a room entry: the entered room ringed green (the step before's first imagined
/// node named its type) or red, and a line saying what was imagined and what it is, with the
/// episode's tally so far.
void draw_hindsight(const GraphCanvas& g, const EpisodeView& view, const PanelRect& panel) {
  const auto& steps = view.trace->steps;
  int right = 0, entries = 0;
  for (const auto& c : engine::room_entry_checks(steps))
    if (c.step <= g.r.step) ++entries, right += c.right();
  const PanelRect area = content_rect(panel);
  const auto check = engine::room_entry_check(steps, static_cast<size_t>(view.step));
  std::string line;
  if (check) {
    const bool ok = check->right();
    if (g.r.room >= 0 && static_cast<size_t>(g.r.room) < g.l.rooms.size())
      g.dl->AddCircle(g.l.rooms[static_cast<size_t>(g.r.room)], g.l.room_radius + 7, u32(ok ? kRight : kWrong), 28, 3.0f);
    line = std::string("hindsight: entered ") + code_name(check->actual) + ", imagined " + code_name(check->predicted) +
           (ok ? ": right" : ": wrong");
  } else if (entries > 0) {
    line = "hindsight:";
  }
  if (entries > 0) {
    const std::string tally = std::to_string(right) + "/" + std::to_string(entries);
    const std::string full = line + "   " + tally + " room entries imagined right so far";
    line = ImGui::CalcTextSize(full.c_str()).x <= area.w ? full : line + "   " + tally + " right";
  }
  if (!line.empty())
    text_at(g.dl, {area.x, area.y + area.h - 26}, u32(check ? (check->right() ? kRight : kWrong) : kDimText), line);
}

}  // namespace

void draw_scene_graph_panel(const EpisodeView& view, const UiState& ui, const PanelRect& panel) {
  const engine::StepRecord& r = view.record();
  // the implementation's name up to its explanation in brackets
  const std::string source = r.prediction.source.empty() ? "no predictor" : r.prediction.source.substr(0, r.prediction.source.find(" ("));
  const engine::MappingCheck truth = engine::check_mapping(view.trace->steps, static_cast<size_t>(view.step));
  const size_t nr = r.graph.rooms.size(), nc = r.graph.cameras.size();
  std::string title = "Scene graph   " + std::to_string(nr) + (nr == 1 ? " room, " : " rooms, ") + std::to_string(nc) +
                      (nc == 1 ? " camera, " : " cameras, ") + std::to_string(r.prediction.nodes.size()) + " imagined (" +
                      source + ")";
  if (truth.merges() > 0) title += "   " + std::to_string(truth.merges()) + (truth.merges() == 1 ? " wrong merge" : " wrong merges");
  if (truth.splits() > 0) title += "   " + std::to_string(truth.splits()) + " split";
  ImDrawList* dl = begin_panel("##graph", title, panel);
  const SceneGraphLayout l = scene_graph_layout(r, panel);
  const GraphCanvas g{r, l, dl, truth, view.trace->steps};
  for (const ImVec2& p : l.rooms)
    reserve_label_box({p.x - l.room_radius, p.y - l.room_radius}, {p.x + l.room_radius, p.y + l.room_radius}, "room");
  for (const ImVec2& p : l.imagined)
    reserve_label_box({p.x - l.room_radius, p.y - l.room_radius}, {p.x + l.room_radius, p.y + l.room_radius}, "imagined");
  draw_structure(g, r.graph.building.empty() ? view.trace->building : r.graph.building);
  draw_rooms(g);             // first: a room's own probability label has the first pick of spots
  draw_prediction_edges(g);
  draw_cameras(g);
  draw_imagined(g);
  draw_hindsight(g, view, panel);
  const PanelRect c = content_rect(panel);
  // the longest legend that fits the panel's width
  for (const char* legend : {"dashed: imagined  yellow: current  camera ring: true room  red: wrong merge  orange: split",
                             "dashed: imagined  yellow: current  ring: true room  red: merge  orange: split",
                             "ring: true room  red: wrong merge  orange: split"})
    if (ImGui::CalcTextSize(legend).x <= c.w) {
      text_at(dl, {c.x, c.y + c.h - 12}, u32(kDimText), legend);
      break;
    }
  (void)ui;
  end_panel();
}

}  // namespace toponav::ui
