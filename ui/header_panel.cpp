#include "ui/header_panel.h"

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
  std::string instr = "\"" + t.instruction + "\"";
  const float max_w = panel.w * 0.62f;
  while (instr.size() > 8 && ImGui::CalcTextSize(instr.c_str()).x > max_w) instr = instr.substr(0, instr.size() - 5) + "...\"";
  text_at(dl, {x, panel.y + 6}, u32(kTitleText), instr);
  char line[320];
  std::snprintf(line, sizeof line, "goal: %s   agent: %s   episode %s   building %s", code_name(t.episode.goal_region_label).c_str(),
                t.agent.c_str(), t.instr_id.c_str(), t.building.c_str());
  text_at(dl, {x, panel.y + 24}, u32(kDimText), line);
  char step[64];
  std::snprintf(step, sizeof step, "step %d / %d", view.step + 1, view.steps());
  const std::string right = (view.label.empty() ? "" : view.label + "   ") + step;
  const ImVec2 rs = ImGui::CalcTextSize(right.c_str());
  text_at(dl, {panel.x + panel.w - rs.x - kPanelPad, panel.y + 6}, u32(kHighlight), right);
  const std::string out = outcome_so_far(view);
  const ImVec2 os = ImGui::CalcTextSize(out.c_str());
  text_at(dl, {panel.x + panel.w - os.x - kPanelPad, panel.y + 24}, u32(kTitleText), out);
  dl->AddLine({panel.x, panel.y + panel.h - 1}, {panel.x + panel.w, panel.y + panel.h - 1}, u32(kDimText, 120));
  end_panel();
}

}  // namespace toponav::ui
