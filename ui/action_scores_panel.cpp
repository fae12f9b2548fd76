#include "ui/action_scores_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/region_codes.h"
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
  const std::vector<std::pair<std::string, double>>* terms;
  const engine::ClassDistribution* view;  //!< u_i, the view towards the candidate (null for STOP)
};

/// One colour per kind of term, the same in every row and in the legend.
Rgb term_color(const std::string& name) {
  if (name == "goal in view" || name == "room is the goal type") return {90, 200, 110};
  if (name == "subgoal in view") return {255, 214, 0};
  if (name == "frontier") return {90, 150, 240};
  if (name == "progress") return {200, 120, 230};
  if (name == "correction") return {240, 130, 60};
  return {170, 170, 176};  // bias, network, heuristic
}

/// Under the probability bar: each term as a segment as wide as its size, positive ones from the
/// left, negative ones (darker, hatched by a line) after them — the logit's make-up at a glance.
void draw_terms(ImDrawList* dl, const PanelRect& b, const std::vector<std::pair<std::string, double>>& terms) {
  double total = 0;
  for (const auto& [n, v] : terms) total += std::fabs(v);
  if (total <= 1e-9) return;
  const float y0 = b.y + b.h + 1, y1 = y0 + 3;
  const float scale = b.w / static_cast<float>(std::max(total, 2.0));  // a full bar is |terms| = 2 or more
  float x = b.x;
  for (bool positive : {true, false})
    for (const auto& [name, v] : terms) {
      if ((v >= 0) != positive || v == 0) continue;
      const float w = static_cast<float>(std::fabs(v)) * scale;
      const Rgb c = term_color(name);
      dl->AddRectFilled({x, y0}, {x + w, y1}, positive ? u32(c) : u32(c, 110));
      if (!positive) dl->AddLine({x, y0}, {x + w, y1}, IM_COL32(0, 0, 0, 255), 1.0f);
      x += w;
    }
}

std::string tooltip(const Row& row) {
  std::string t = row.name + (row.masked ? "   masked: " + row.rule : "");
  char line[96];
  std::snprintf(line, sizeof line, "\nlogit %+.3f", row.logit);
  t += line;
  if (row.terms && !row.terms->empty()) {
    t += " =";
    for (const auto& [name, v] : *row.terms) {
      std::snprintf(line, sizeof line, "\n  %+.3f  %s", v, name.c_str());
      t += line;
    }
  }
  if (!row.masked) {
    std::snprintf(line, sizeof line, "\np %.3f", row.prob);
    t += line;
  }
  if (row.view && !row.view->empty()) {
    t += "\nview towards it (u_i):";
    for (const auto& [k, q] : top_k(*row.view, 3)) {
      std::snprintf(line, sizeof line, "\n  %s %.3f", code_name(sim::kRegionCodes[static_cast<size_t>(k)].code).c_str(), q);
      t += line;
    }
  }
  return t;
}

}  // namespace

std::vector<PanelRect> action_bar_rects(const PanelRect& panel, int rows) {
  const PanelRect c = content_rect(panel);
  const float legend_h = 32.0f;  // the legend and the terms' colours
  const float row_h = std::floor(std::min(24.0f, (c.h - legend_h) / std::max(1, rows)));
  std::vector<PanelRect> out;
  for (int i = 0; i < rows; ++i)
    out.push_back({c.x + kLabelW, c.y + i * row_h + 2, c.w - kLabelW - kValueW, std::max(4.0f, row_h - 6)});
  return out;
}

void draw_action_scores_panel(const EpisodeView& view, UiState& ui, const PanelRect& panel) {
  const engine::StepRecord& r = view.record();
  ImDrawList* dl = begin_panel("##scores", "Action scores   (softmax over unmasked actions)", panel);
  std::vector<Row> rows;
  for (size_t i = 0; i < r.candidates.size(); ++i) {
    const auto& c = r.candidates[i];
    rows.push_back({short_id(c.viewpoint), c.prob, c.logit, c.masked, static_cast<int>(i) == r.chosen,
                    !r.teacher.empty() && r.teacher == c.viewpoint, c.visited, c.mask_rule, &c.terms, &c.view});
  }
  rows.push_back({"STOP", r.stop_prob, r.stop_logit, r.stop_masked, r.stopped(), r.teacher.empty(), false,
                  r.stop_mask_rule, &r.stop_terms, nullptr});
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
    if (row.terms) draw_terms(dl, b, *row.terms);
    char lg[48];
    std::snprintf(lg, sizeof lg, "%+.2f", row.logit);
    text_at(dl, {b.x + b.w + 6, ty}, u32(kDimText), lg);
    if (row.teacher) text_at(dl, {b.x + b.w + 52, ty}, u32(kTeacher), "T");
    if (PanelRect{b.x - kLabelW, b.y, b.w + kLabelW + kValueW, b.h}.contains(mouse.x, mouse.y)) {
      if (ImGui::IsWindowHovered()) ImGui::SetTooltip("%s", tooltip(row).c_str());
      if (clicked) ui.clicked_candidate = i + 1 == rows.size() ? -1 : static_cast<int>(i);
    }
  }
  const PanelRect c = content_rect(panel);
  std::string legend = "yellow = chosen";
  if (r.forced) legend += " (forced by the user)";
  legend += "   T = teacher   (v) = visited   right: logit";
  text_at(dl, {c.x, c.y + c.h - 14}, u32(kDimText), legend);
  // the terms' colours, over the legend line: what the strips under the bars are made of
  std::vector<std::string> names;
  for (const Row& row : rows)
    if (row.terms)
      for (const auto& [name, v] : *row.terms)
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  float x = c.x;
  const float y = c.y + c.h - 30;
  if (!names.empty()) {
    text_at(dl, {x, y}, u32(kDimText), "logit terms:");
    x += ImGui::CalcTextSize("logit terms:").x + 6;
  }
  for (const std::string& n : names) {
    const float w = ImGui::CalcTextSize(n.c_str()).x;
    if (x + 12 + w > c.x + c.w) break;
    dl->AddRectFilled({x, y + 5}, {x + 8, y + 11}, u32(term_color(n)));
    text_at(dl, {x + 11, y}, u32(kDimText), n);
    x += 11 + w + 10;
  }
  end_panel();
}

}  // namespace toponav::ui
