#include "ui/map_panel.h"

#include <algorithm>
#include <cstdio>
#include <unordered_map>

#include "engine/perception.h"
#include "ui/draw_util.h"

namespace toponav::ui {

PanelRect map_image_rect(const EpisodeView& view, const PanelRect& panel) {
  const PanelRect c = content_rect(panel);
  const float avail_h = c.h - 16.0f;  // legend line
  if (!view.map || view.map->image.empty()) return {c.x, c.y, c.w, avail_h};
  const float iw = static_cast<float>(view.map->image.cols), ih = static_cast<float>(view.map->image.rows);
  const float s = std::min(c.w / iw, avail_h / ih);
  return {std::floor(c.x + (c.w - iw * s) / 2), std::floor(c.y + (avail_h - ih * s) / 2), iw * s, ih * s};
}

void draw_map_panel(const EpisodeView& view, const UiState& ui, const PanelRect& panel) {
  const engine::StepRecord& r = view.record();
  const engine::Trace& t = *view.trace;
  std::string subgoal = "-";
  if (!r.prediction.empty()) {
    const auto tk = top_k(r.prediction.subgoal(), 1);
    if (!tk.empty()) {
      char b[64];
      std::snprintf(b, sizeof b, "%s %.2f", code_name(engine::argmax_code(r.prediction.subgoal())).c_str(), tk[0].second);
      subgoal = b;
    }
  }
  std::string title = "Top-down map";
  if (view.map && !view.map->panels.empty()) {
    std::string floors;
    for (const MapPanel& p : view.map->panels) floors += (floors.empty() ? "" : ", ") + std::to_string(p.floor);
    title += (view.map->panels.size() == 1 ? "   floor " : "   floors ") + floors;
  }
  // the true next room on the shortest path, by name (the index alone says nothing to a person)
  std::string next = "-";
  if (r.truth.next_region >= 0) {
    char type = 0;
    if (view.building)
      for (const sim::Region& reg : view.building->regions)
        if (reg.index == r.truth.next_region) type = reg.code;
    next = (type ? code_name(type) + " " : std::string()) + "(region " + std::to_string(r.truth.next_region) + ")";
  } else if (r.truth.distance_to_goal == 0.0) {
    next = "here";
  }
  title += "   subgoal: " + subgoal + "   true next room: " + next;
  ImDrawList* dl = begin_panel("##map", title, panel);
  const PanelRect im = map_image_rect(view, panel);
  if (!view.building || !view.map || view.map->panels.empty() || !view.map_texture.valid()) {
    dl->AddRectFilled(im.min(), im.max(), IM_COL32(58, 60, 66, 255));
    text_at(dl, {im.x + 10, im.y + im.h / 2 - 7}, u32(kDimText),
            view.building ? "no map for this floor" : "building not found: pass --buildings DIR");
    end_panel();
    return;
  }
  dl->AddImage(view.map_texture.id, im.min(), im.max());
  const float s = im.w / static_cast<float>(view.map->image.cols);
  const auto& vps = view.building->nav.viewpoints;
  std::unordered_map<std::string, int> index;
  for (size_t i = 0; i < vps.size(); ++i) index[vps[i].id] = static_cast<int>(i);
  // each viewpoint's floor panel (-1: on no floor shown)
  std::vector<int> panel_of(vps.size(), -1);
  for (size_t p = 0; p < view.map->panels.size(); ++p)
    for (int v : view.map->panels[p].viewpoints) panel_of[static_cast<size_t>(v)] = static_cast<int>(p);
  auto px = [&](int v) {
    const cv::Point2f q = view.map->panels[static_cast<size_t>(panel_of[static_cast<size_t>(v)])].to_pixel(vps[static_cast<size_t>(v)].position);
    return ImVec2{im.x + q.x * s, im.y + q.y * s};
  };
  auto here = [&](const std::string& id) {
    auto it = index.find(id);
    return it != index.end() && panel_of[static_cast<size_t>(it->second)] >= 0 ? it->second : -1;
  };
  // a segment on one floor, or a hop between floors: a ring at each end
  auto segment = [&](int a, int b, ImU32 col, float thick, bool dashed) {
    if (a < 0 || b < 0 || a == b) return;
    if (panel_of[static_cast<size_t>(a)] != panel_of[static_cast<size_t>(b)]) {
      dl->AddCircle(px(a), 9, col, 16, 2.0f);
      dl->AddCircle(px(b), 9, col, 16, 2.0f);
      return;
    }
    if (dashed) dashed_line(dl, px(a), px(b), col, thick, 5.0f);
    else dl->AddLine(px(a), px(b), col, thick);
  };
  // the floor the agent is on: its panel framed
  const int cur = here(r.viewpoint);
  if (cur >= 0 && view.map->panels.size() > 1) {
    const cv::Rect& pr = view.map->panels[static_cast<size_t>(panel_of[static_cast<size_t>(cur)])].rect;
    dl->AddRect({im.x + pr.x * s - 2, im.y + pr.y * s - 2}, {im.x + (pr.x + pr.width) * s + 2, im.y + (pr.y + pr.height) * s + 2},
                u32(kHighlight), 0, 0, 2.0f);
  }
  const char goal = t.episode.goal_region_label;
  // goal rooms: rings around every viewpoint of the goal type
  for (size_t v = 0; v < vps.size(); ++v)
    if (goal && panel_of[v] >= 0 && vps[v].region_code == goal) dl->AddCircle(px(static_cast<int>(v)), 7, u32(kTeacher), 16, 2.0f);
  // the predicted subgoal: G* names its true region, so ring that region's viewpoints
  if (!r.prediction.empty() && r.prediction.nodes.front().true_region >= 0)
    for (size_t v = 0; v < vps.size(); ++v)
      if (panel_of[v] >= 0 && vps[v].region_index == r.prediction.nodes.front().true_region)
        dashed_circle(dl, px(static_cast<int>(v)), 10, u32(kHighlight), 1.5f, 6);
  // the episode's shortest path (start → nearest goal viewpoint)
  for (size_t i = 1; i < t.episode.path.size(); ++i)
    segment(here(t.episode.path[i - 1]), here(t.episode.path[i]), u32(kShortestPath, 220), 2.0f, true);
  // the path so far: the decision viewpoints up to this step, plus the hop this step takes
  for (int k = 1; k <= view.step; ++k) segment(here(t.steps[k - 1].viewpoint), here(t.steps[k].viewpoint), u32(kPathSoFar), 3.0f, false);
  if (!r.stopped()) segment(here(r.viewpoint), here(r.chosen_viewpoint()), u32(kHighlight), 2.5f, true);
  const int start = here(t.steps.front().viewpoint);
  if (start >= 0) {
    const ImVec2 p = px(start);
    dl->AddRectFilled({p.x - 5, p.y - 5}, {p.x + 5, p.y + 5}, IM_COL32(255, 255, 255, 255));
  }
  if (cur >= 0) {
    const ImVec2 p = px(cur);
    // heading 0 is +y (up in the image), clockwise
    const float hx = static_cast<float>(std::sin(r.heading)), hy = static_cast<float>(-std::cos(r.heading));
    dl->AddCircleFilled(p, 7, u32(kPathSoFar), 16);
    dl->AddCircle(p, 8, IM_COL32(255, 255, 255, 255), 16, 2.0f);
    dl->AddLine(p, {p.x + hx * 18, p.y + hy * 18}, IM_COL32(255, 255, 255, 255), 2.5f);
  }
  const PanelRect c = content_rect(panel);
  const std::string legend = "red: path so far   white dashed: shortest path   green rings: goal (" + code_name(goal) + ")";
  text_at(dl, {c.x, c.y + c.h - 14}, u32(kDimText), legend);
  (void)ui;
  end_panel();
}

}  // namespace toponav::ui
