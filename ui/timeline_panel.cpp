#include "ui/timeline_panel.h"

#include <algorithm>

#include "ui/draw_util.h"

namespace toponav::ui {

void advance_playback(UiState& ui, int steps, double dt) {
  if (!ui.playing || steps <= 0) return;
  ui.play_clock += dt;
  const double period = 1.0 / std::max(0.1, ui.play_steps_per_second);
  while (ui.play_clock >= period) {
    ui.play_clock -= period;
    if (ui.step + 1 >= steps) {
      ui.playing = false;
      break;
    }
    ++ui.step;
  }
}

void draw_timeline_panel(const EpisodeView& view, UiState& ui, const PanelRect& panel, bool keyboard) {
  const int n = view.steps();
  begin_panel("##timeline", "", panel);
  ImGui::SetCursorScreenPos({panel.x + kPanelPad, panel.y + 8});
  auto forward = [&] {
    if (ui.step + 1 < n) ++ui.step;
    else if (ui.live) ui.step_live = true;
  };
  if (ImGui::Button("|<")) ui.step = 0;
  ImGui::SameLine();
  if (ImGui::Button("<")) ui.step = std::max(0, ui.step - 1);
  ImGui::SameLine();
  if (ImGui::Button(ui.playing ? "pause" : "play ")) ui.playing = !ui.playing;
  ImGui::SameLine();
  if (ImGui::Button(">")) forward();
  ImGui::SameLine();
  if (ImGui::Button(">|")) ui.step = n - 1;
  ImGui::SameLine();
  ImGui::SetNextItemWidth(std::max(60.0f, panel.w - 330.0f));
  int shown = ui.step + 1;
  if (ImGui::SliderInt("##scrub", &shown, 1, std::max(1, n), "step %d")) ui.step = shown - 1;
  ImGui::SameLine();
  ImGui::TextColored(ImVec4(0.63f, 0.64f, 0.67f, 1.0f), "%s", ui.live ? "live: > past the end steps the agent" : "<- -> Home End Space");
  if (keyboard && !ImGui::GetIO().WantTextInput) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))) ui.step = std::max(0, ui.step - 1);
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow))) forward();
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Home))) ui.step = 0;
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_End))) ui.step = n - 1;
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space), false)) ui.playing = !ui.playing;
  }
  ui.step = std::clamp(ui.step, 0, std::max(0, n - 1));
  end_panel();
}

}  // namespace toponav::ui
