#include "ui/perception_panel.h"

#include <algorithm>
#include <cstdio>

#include "sim/region_codes.h"
#include "ui/draw_util.h"

namespace toponav::ui {
namespace {

/// One labelled horizontal bar; returns the next row's y.
float bar(ImDrawList* dl, float x, float y, float w, const std::string& label, double p, Rgb col) {
  const float label_w = 92.0f, h = 13.0f;
  text_at(dl, {x, y}, u32(kTitleText), label);
  const float bx = x + label_w, bw = w - label_w - 44;
  dl->AddRectFilled({bx, y + 1}, {bx + bw, y + h}, IM_COL32(48, 50, 56, 255));
  dl->AddRectFilled({bx, y + 1}, {bx + bw * static_cast<float>(std::clamp(p, 0.0, 1.0)), y + h}, u32(col));
  char t[16];
  std::snprintf(t, sizeof t, "%.2f", p);
  text_at(dl, {bx + bw + 4, y}, u32(kDimText), t);
  return y + h + 3;
}

float heading(ImDrawList* dl, float x, float y, const std::string& s) {
  text_at(dl, {x, y}, u32(kHighlight, 230), s);
  return y + 16;
}

}  // namespace

void draw_perception_panel(const EpisodeView& view, const UiState& ui, const PanelRect& panel) {
  const engine::StepRecord& r = view.record();
  ImDrawList* dl = begin_panel("##perception", "Perception", panel);
  const PanelRect c = content_rect(panel);
  const int k = std::max(1, view.trace->top_k);
  float y = c.y;
  y = heading(dl, c.x, y, "this camera, top " + std::to_string(k) + "   (true: " + code_name(r.truth.type) + ")");
  for (const auto& [i, p] : top_k(r.perception, k))
    y = bar(dl, c.x, y, c.w, std::string(sim::kRegionCodes[i].name), p, region_code_color(sim::kRegionCodes[i].code));
  y += 4;
  const float bottom = c.y + c.h;
  // what the views towards this viewpoint said before it was reached (fused into the bars above)
  if (!r.view_evidence.empty() && y + 16 * 3 < bottom) {
    char beta[48];
    if (view.trace->view_evidence > 0) std::snprintf(beta, sizeof beta, "views towards here (fused, ^%.2g)", view.trace->view_evidence);
    else std::snprintf(beta, sizeof beta, "views towards here (not fused)");
    y = heading(dl, c.x, y, beta);
    for (const auto& [i, p] : top_k(r.view_evidence, std::min(k, 2)))
      y = bar(dl, c.x, y, c.w, std::string(sim::kRegionCodes[i].name), p, region_code_color(sim::kRegionCodes[i].code));
    y += 4;
  }
  if (r.room >= 0 && r.room < static_cast<int>(r.graph.rooms.size())) {
    const engine::RoomNode& room = r.graph.rooms[static_cast<size_t>(r.room)];
    y = heading(dl, c.x, y,
                "room " + std::to_string(r.room) + " fused over " + std::to_string(room.cameras.size()) + (room.cameras.size() == 1 ? " camera" : " cameras"));
    for (const auto& [i, p] : top_k(room.probs, k))
      y = bar(dl, c.x, y, c.w, std::string(sim::kRegionCodes[i].name), p, region_code_color(sim::kRegionCodes[i].code));
  }
  y += 4;
  // The join decision: the best room above 0.5 (docs/engine.md, Mapping), best first.
  if (!r.room_scores.empty()) {
    y = heading(dl, c.x, y, "room scores (new camera; best > 0.5 joins)");
    auto rooms = r.room_scores;
    std::stable_sort(rooms.begin(), rooms.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    for (size_t i = 0; i < rooms.size() && y + 16 < bottom; ++i) {
      const auto [room, s] = rooms[i];
      const bool joined = i == 0 && s > 0.5;
      y = bar(dl, c.x, y, c.w, "room " + std::to_string(room), s, joined ? Rgb{94, 201, 98} : Rgb{120, 130, 150});
    }
    y += 4;
  }
  y = heading(dl, c.x, y, r.new_camera ? "same-room scores per camera" : "same-room scores (revisit)");
  if (r.same_room.empty()) text_at(dl, {c.x, y}, u32(kDimText), "none: first camera or revisit");
  auto scores = r.same_room;
  std::stable_sort(scores.begin(), scores.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  for (size_t i = 0; i < scores.size() && y + 16 < bottom; ++i) {
    const auto [cam, s] = scores[i];
    std::string label = "cam " + std::to_string(cam);
    if (cam >= 0 && cam < static_cast<int>(r.graph.cameras.size()))
      label += " r" + std::to_string(r.graph.cameras[static_cast<size_t>(cam)].room);
    const float y0 = y;
    y = bar(dl, c.x, y, c.w, label, s, s > 0.5 ? Rgb{94, 201, 98} : Rgb{120, 130, 150});
    const float tx = c.x + 92 + (c.w - 92 - 44) * 0.5f;
    dl->AddLine({tx, y0}, {tx, y0 + 14}, IM_COL32(255, 255, 255, 200), 1.0f);
  }
  (void)ui;
  end_panel();
}

}  // namespace toponav::ui
