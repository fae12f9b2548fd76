#include "ui/header_panel.h"

#include <algorithm>
#include <cstdio>

#include "ui/draw_util.h"

namespace toponav::ui {

std::string outcome_so_far(const EpisodeView& view) {
  const engine::StepRecord& r = view.record();
  const char goal = view.trace->episode.goal_region_label;
  char b[256];
  std::snprintf(b, sizeof b, "in %s, %.1f m to goal", code_name(r.truth.type).c_str(), r.truth.distance_to_goal);
  std::string s = b;
  const bool last = view.step + 1 == view.steps();
  if (view.outcome && last) {
    s += view.outcome->success ? "  |  SUCCESS" : "  |  FAILURE";
    for (const auto& tag : view.outcome->tags) s += " " + tag;
  } else if (r.stopped()) {
    s += goal && r.truth.type == goal ? "  |  STOP: success" : "  |  STOP: wrong room";
  } else if (last && view.steps() >= view.trace->max_steps) {
    s += "  |  out of steps";
  }
  return s;
}

void draw_header_panel(const EpisodeView& view, const PanelRect& panel) {
  const engine::Trace& t = *view.trace;
  ImDrawList* dl = begin_panel("##header", "", panel);
  const float x = panel.x + kPanelPad;
  char step[64];
  std::snprintf(step, sizeof step, "step %d / %d", view.step + 1, view.steps());
  const std::string right = (view.label.empty() ? "" : view.label + "   ") + step;
  const ImVec2 rs = ImGui::CalcTextSize(right.c_str());
  const std::string out = outcome_so_far(view);
  const ImVec2 os = ImGui::CalcTextSize(out.c_str());
  // the left texts give way to the right ones (a half-width view of side by side is narrow)
  auto fit = [](const std::string& s, float max_w, const std::string& tail) {
    if (ImGui::CalcTextSize(s.c_str()).x <= max_w) return s;
    std::string base = s;
    while (base.size() > 4 && ImGui::CalcTextSize((base + tail).c_str()).x > max_w) base.pop_back();
    return base + tail;
  };
  const float instr_w = std::min(panel.w * 0.62f, panel.w - rs.x - 3 * kPanelPad);
  const std::string quoted = "\"" + t.instruction + "\"";
  const std::string instr = ImGui::CalcTextSize(quoted.c_str()).x <= instr_w ? quoted : fit("\"" + t.instruction, instr_w, "...\"");
  text_at(dl, {x, panel.y + 6}, u32(kTitleText), instr);
  char line[320];
  std::snprintf(line, sizeof line, "goal: %s   agent: %s   episode %s   building %s", code_name(t.episode.goal_region_label).c_str(),
                t.agent.c_str(), t.instr_id.c_str(), t.building.c_str());
  text_at(dl, {x, panel.y + 24}, u32(kDimText), fit(line, panel.w - os.x - 3 * kPanelPad, "..."));
  text_at(dl, {panel.x + panel.w - rs.x - kPanelPad, panel.y + 6}, u32(kHighlight), right);
  text_at(dl, {panel.x + panel.w - os.x - kPanelPad, panel.y + 24}, u32(kTitleText), out);
  dl->AddLine({panel.x, panel.y + panel.h - 1}, {panel.x + panel.w, panel.y + panel.h - 1}, u32(kDimText, 120));
  end_panel();
}

}  // namespace toponav::ui
