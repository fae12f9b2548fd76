#include "ui/panorama_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ui/draw_util.h"

namespace toponav::ui {

PanelRect panorama_image_rect(const PanelRect& panel) {
  const PanelRect c = content_rect(panel);
  // one text line under the image for the legend
  const float avail_h = c.h - 16.0f;
  float w = c.w, h = c.w / 2.0f;
  if (h > avail_h) {
    h = avail_h;
    w = 2.0f * h;
  }
  w = std::floor(w);
  h = std::floor(w / 2.0f);
  return {std::floor(c.x + (c.w - w) / 2.0f), c.y, w, h};
}

float panorama_column(const PanelRect& image, double rel_heading) {
  const double pi = std::numbers::pi;
  double r = std::fmod(rel_heading + pi, 2.0 * pi);
  if (r < 0) r += 2.0 * pi;
  return image.x + static_cast<float>(r / (2.0 * pi)) * image.w;
}

float panorama_row(const PanelRect& image, double elevation) {
  return image.y + static_cast<float>(0.5 - elevation / std::numbers::pi) * image.h;
}

void draw_panorama_panel(const EpisodeView& view, UiState& ui, const PanelRect& panel) {
  const engine::StepRecord& r = view.record();
  char title[160];
  if (view.hop > 0.0 && r.chosen >= 0)
    std::snprintf(title, sizeof title, "Panorama   moving to %s   %.0f%% of the hop", short_id(r.chosen_viewpoint()).c_str(),
                  view.hop * 100.0);
  else
    std::snprintf(title, sizeof title, "Panorama   viewpoint %s   heading %.0f deg", short_id(r.viewpoint).c_str(),
                  r.heading * 180.0 / std::numbers::pi);
  ImDrawList* dl = begin_panel("##panorama", title, panel);
  const PanelRect im = panorama_image_rect(panel);
  if (view.panorama.valid()) {
    dl->AddImage(view.panorama.id, im.min(), im.max());
    if (ui.overlay != PanoOverlay::kNone && view.overlay.valid())
      dl->AddImage(view.overlay.id, im.min(), im.max(), {0, 0}, {1, 1},
                   IM_COL32(255, 255, 255, static_cast<int>(ui.overlay_alpha * 255)));
  } else {
    dl->AddRectFilled(im.min(), im.max(), IM_COL32(58, 60, 66, 255));
    const char* msg = "graph-only building: no panorama (candidates at their headings)";
    const ImVec2 ts = ImGui::CalcTextSize(msg);
    text_at(dl, {im.x + (im.w - ts.x) / 2, im.y + im.h * 0.25f}, u32(kDimText), msg);
  }
  // the agent's heading: the centre column
  const float cx = panorama_column(im, 0.0);
  dashed_line(dl, {cx, im.y}, {cx, im.y + im.h}, IM_COL32(255, 255, 255, 160), 1.0f, 4.0f);
  place_label(dl, {{cx + 3, im.y + 2}, {cx - 3 - ImGui::CalcTextSize("heading").x, im.y + 2}}, IM_COL32(255, 255, 255, 220), "heading");

  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const bool clicked = ImGui::IsWindowHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left);
  for (const engine::CandidateRecord& c : r.candidates) {  // markers first: no label may hide one
    const float x = panorama_column(im, c.rel_heading), y = panorama_row(im, c.elevation);
    reserve_label_box({x - kMarkerRadius - 1, y - kMarkerRadius - 1}, {x + kMarkerRadius + 1, y + kMarkerRadius + 1}, "marker");
  }
  for (size_t i = 0; i < r.candidates.size(); ++i) {
    const engine::CandidateRecord& c = r.candidates[i];
    const float x = panorama_column(im, c.rel_heading);
    const float y = panorama_row(im, c.elevation);
    const Rgb col = c.masked ? kMasked : score_color(c.prob);
    dl->AddLine({x, im.y + im.h * 0.2f}, {x, im.y + im.h * 0.8f}, u32(col, 150), 2.0f);
    dl->AddCircleFilled({x, y}, kMarkerRadius, u32(col), 20);
    dl->AddCircle({x, y}, kMarkerRadius + 1.0f, IM_COL32(0, 0, 0, 255), 20, 1.5f);
    const bool chosen = static_cast<int>(i) == r.chosen;
    if (chosen) dl->AddCircle({x, y}, kMarkerRadius + 5.0f, u32(kHighlight), 20, 3.0f);
    char label[64];
    std::snprintf(label, sizeof label, c.masked ? "%s masked" : "%s %.2f", short_id(c.viewpoint).substr(0, 4).c_str(),
                  c.prob);
    const ImVec2 ts = ImGui::CalcTextSize(label);
    // above the marker, else below it, else higher up its line: close candidates must not cover
    // each other; kept inside the image so a candidate behind the agent is not cut at the edge
    const float lx = std::clamp(x - ts.x / 2, im.x + 2, std::max(im.x + 2, im.x + im.w - ts.x - 2));
    place_label(dl, {{lx, y - kMarkerRadius - 18}, {lx, y + kMarkerRadius + 18},
                     {lx, y - kMarkerRadius - 36}, {lx, y + kMarkerRadius + 36},
                     {x + kMarkerRadius + 6, y - ts.y / 2}, {x - kMarkerRadius - 6 - ts.x, y - ts.y / 2}},
                chosen ? u32(kHighlight) : IM_COL32(255, 255, 255, 255), label, IM_COL32(0, 0, 0, 170));
    if (!r.teacher.empty() && c.viewpoint == r.teacher)
      place_label(dl, {{x - 3, y + kMarkerRadius + 4}, {x + kMarkerRadius + 3, y + 2}, {x - kMarkerRadius - 11, y + 2}},
                  u32(kTeacher), "T", IM_COL32(0, 0, 0, 170));
    const float dx = mouse.x - x, dy = mouse.y - y;
    if (dx * dx + dy * dy <= (kMarkerRadius + 4) * (kMarkerRadius + 4)) {
      ImGui::SetTooltip("%s\nheading %.0f deg, %.1f m\nlogit %.3f  prob %.3f%s%s", c.viewpoint.c_str(),
                        c.heading * 180.0 / std::numbers::pi, c.distance, c.logit, c.prob,
                        c.masked ? "\nmasked: " : "", c.masked ? c.mask_rule.c_str() : "");
      if (clicked) ui.clicked_candidate = static_cast<int>(i);
    }
  }
  // legend line under the image
  const float ly = im.y + im.h + 3;
  float lx = im.x;
  for (double p : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    dl->AddRectFilled({lx, ly + 2}, {lx + 12, ly + 12}, u32(score_color(p)));
    lx += 14;
  }
  const char* legend = "score 0..1   grey = masked   yellow ring = chosen   T = teacher";
  place_label(dl, {{lx + 4, ly}}, u32(kDimText), legend);
  if (r.stopped()) {  // at the image's right end of the legend line, else on the image's top-right corner
    const ImVec2 ts = ImGui::CalcTextSize("action: STOP");
    place_label(dl, {{im.x + im.w - ts.x, ly}, {im.x + im.w - ts.x - 4, im.y + 4}}, u32(kHighlight), "action: STOP",
                IM_COL32(0, 0, 0, 170));
  }
  end_panel();
}

}  // namespace toponav::ui
