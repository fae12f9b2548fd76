#include "ui/action_scores_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ui/draw_util.h"

namespace toponav::ui {
namespace {

constexpr float kLabelW = 96.0f;   //!< px, left column with the action's name
constexpr float kValueW = 70.0f;   //!< px, right column with the logit

struct Row {
  std::string name;
  double prob, logit;
  bool masked, chosen, teacher, visited;
  std::string rule;
};

}  // namespace

std::vector<PanelRect> action_bar_rects(const PanelRect& panel, int rows) {
  const PanelRect c = content_rect(panel);
  const float legend_h = 16.0f;
  const float row_h = std::floor(std::min(24.0f, (c.h - legend_h) / std::max(1, rows)));
  std::vector<PanelRect> out;
  for (int i = 0; i < rows; ++i)
    out.push_back({c.x + kLabelW, c.y + i * row_h + 2, c.w - kLabelW - kValueW, std::max(4.0f, row_h - 6)});
  return out;
}

void draw_action_scores_panel(const EpisodeView& view, UiState& ui, const PanelRect& panel) {
  const engine::StepRecord& r = view.record();
  ImDrawList* dl = begin_panel("##scores", "Action scores (softmax over unmasked actions)", panel);
  std::vector<Row> rows;
  for (size_t i = 0; i < r.candidates.size(); ++i) {
    const auto& c = r.candidates[i];
    rows.push_back({short_id(c.viewpoint), c.prob, c.logit, c.masked, static_cast<int>(i) == r.chosen,
                    !r.teacher.empty() && r.teacher == c.viewpoint, c.visited, c.mask_rule});
  }
  rows.push_back({"STOP", r.stop_prob, r.stop_logit, r.stop_masked, r.stopped(), r.teacher.empty(), false,
                  r.stop_mask_rule});
  const std::vector<PanelRect> bars = action_bar_rects(panel, static_cast<int>(rows.size()));
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const bool clicked = ImGui::IsWindowHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left);
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const PanelRect& b = bars[i];
    const float ty = b.y + (b.h - ImGui::GetTextLineHeight()) / 2;
    if (row.chosen) dl->AddRectFilled({b.x - kLabelW, b.y - 2}, {b.x + b.w + kValueW, b.y + b.h + 2}, u32(kHighlight, 40));
    text_at(dl, {b.x - kLabelW, ty}, row.chosen ? u32(kHighlight) : u32(kTitleText),
            row.name + (row.visited ? " (v)" : ""));
    dl->AddRectFilled(b.min(), b.max(), IM_COL32(48, 50, 56, 255));
    if (row.masked) {
      // a masked action has no probability: a full grey hatched bar naming the rule
      dl->AddRectFilled(b.min(), b.max(), u32(kMasked));
      dl->PushClipRect(b.min(), b.max(), true);
      for (float x = b.x - b.h; x < b.x + b.w; x += 10)
        dl->AddLine({x, b.y + b.h}, {x + b.h, b.y}, IM_COL32(60, 60, 64, 255), 2.0f);
      dl->PopClipRect();
      const std::string t = "masked: " + (row.rule.empty() ? std::string("rule") : row.rule);
      dl->PushClipRect(b.min(), b.max(), true);
      text_at(dl, {b.x + 6, ty}, IM_COL32(230, 230, 230, 255), t);
      dl->PopClipRect();
    } else {
      const float w = static_cast<float>(std::clamp(row.prob, 0.0, 1.0)) * b.w;
      dl->AddRectFilled(b.min(), {b.x + w, b.y + b.h}, u32(score_color(row.prob)));
      char p[32];
      std::snprintf(p, sizeof p, "%.3f", row.prob);
      const ImVec2 ts = ImGui::CalcTextSize(p);
      const float px = w + ts.x + 8 < b.w ? b.x + w + 4 : b.x + w - ts.x - 4;
      text_at(dl, {px, ty}, w + ts.x + 8 < b.w ? u32(kTitleText) : IM_COL32(0, 0, 0, 255), p);
    }
    if (row.chosen) dl->AddRect({b.x - 1, b.y - 1}, {b.x + b.w + 1, b.y + b.h + 1}, u32(kHighlight), 0, 0, 2.0f);
    char lg[48];
    std::snprintf(lg, sizeof lg, "%+.2f", row.logit);
    text_at(dl, {b.x + b.w + 6, ty}, u32(kDimText), lg);
    if (row.teacher) text_at(dl, {b.x + b.w + 52, ty}, u32(kTeacher), "T");
    if (PanelRect{b.x - kLabelW, b.y, b.w + kLabelW + kValueW, b.h}.contains(mouse.x, mouse.y) && clicked)
      ui.clicked_candidate = i + 1 == rows.size() ? -1 : static_cast<int>(i);
  }
  const PanelRect c = content_rect(panel);
  std::string legend = "yellow = chosen";
  if (r.forced) legend += " (forced by the user)";
  legend += "   T = teacher   (v) = visited   right: logit";
  text_at(dl, {c.x, c.y + c.h - 14}, u32(kDimText), legend);
  end_panel();
}

}  // namespace toponav::ui
