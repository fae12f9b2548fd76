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
  if (view.map && !view.map->panels.empty()) title += "   floor " + std::to_string(view.map->panels.front().floor);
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
  const MapPanel& mp = view.map->panels.front();
  const float s = im.w / static_cast<float>(view.map->image.cols);
  auto px = [&](const Eigen::Vector3d& p) {
    const cv::Point2f q = mp.to_pixel(p);
    return ImVec2{im.x + q.x * s, im.y + q.y * s};
  };
  const auto& vps = view.building->nav.viewpoints;
  std::unordered_map<std::string, int> index;
  for (size_t i = 0; i < vps.size(); ++i) index[vps[i].id] = static_cast<int>(i);
  std::vector<uint8_t> on_floor(vps.size(), 0);
  for (int v : mp.viewpoints) on_floor[static_cast<size_t>(v)] = 1;
  auto here = [&](const std::string& id) {
    auto it = index.find(id);
    return it != index.end() && on_floor[static_cast<size_t>(it->second)] ? it->second : -1;
  };
  const char goal = t.episode.goal_region_label;
  // goal rooms: rings around every viewpoint of the goal type
  for (int v : mp.viewpoints)
    if (goal && vps[static_cast<size_t>(v)].region_code == goal)
      dl->AddCircle(px(vps[static_cast<size_t>(v)].position), 7, u32(kTeacher), 16, 2.0f);
  // the predicted subgoal: G* names its true region, so ring that region's viewpoints
  if (!r.prediction.empty() && r.prediction.nodes.front().true_region >= 0)
    for (int v : mp.viewpoints)
      if (vps[static_cast<size_t>(v)].region_index == r.prediction.nodes.front().true_region)
        dashed_circle(dl, px(vps[static_cast<size_t>(v)].position), 10, u32(kHighlight), 1.5f, 6);
  // the episode's shortest path (start → nearest goal viewpoint)
  for (size_t i = 1; i < t.episode.path.size(); ++i) {
    const int a = here(t.episode.path[i - 1]), b = here(t.episode.path[i]);
    if (a >= 0 && b >= 0) dashed_line(dl, px(vps[a].position), px(vps[b].position), u32(kShortestPath, 220), 2.0f, 5.0f);
  }
  // the path so far: the decision viewpoints up to this step, plus the hop this step takes
  for (int k = 1; k <= view.step; ++k) {
    const int a = here(t.steps[k - 1].viewpoint), b = here(t.steps[k].viewpoint);
    if (a >= 0 && b >= 0) dl->AddLine(px(vps[a].position), px(vps[b].position), u32(kPathSoFar), 3.0f);
  }
  if (!r.stopped()) {
    const int a = here(r.viewpoint), b = here(r.chosen_viewpoint());
    if (a >= 0 && b >= 0) dashed_line(dl, px(vps[a].position), px(vps[b].position), u32(kHighlight), 2.5f, 4.0f);
  }
  const int start = here(t.steps.front().viewpoint);
  if (start >= 0) {
    const ImVec2 p = px(vps[start].position);
    dl->AddRectFilled({p.x - 5, p.y - 5}, {p.x + 5, p.y + 5}, IM_COL32(255, 255, 255, 255));
  }
  const int cur = here(r.viewpoint);
  if (cur >= 0) {
    const ImVec2 p = px(vps[cur].position);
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
