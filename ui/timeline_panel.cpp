#include "ui/timeline_panel.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "engine/step_marks.h"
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

namespace {

/// Over the slider: p(STOP) and p(current room is the goal type) as two curves over the steps,
/// and a row of marks — the agent parting from the teacher (red triangle), a wrong merge (red
/// dot), a split (orange dot), a choice a mask forced (grey square); the current step's column lit.
void draw_strip(ImDrawList* dl, const EpisodeView& view, int current, float x0, float x1, float y0) {
  const std::vector<engine::StepMarks> marks = engine::step_marks(view.trace->steps, view.trace->episode.goal_region_label);
  const int n = static_cast<int>(marks.size());
  if (n == 0 || x1 <= x0) return;
  const float chart_h = 22.0f, marks_y = y0 + chart_h + 7;
  auto x_of = [&](int k) { return n == 1 ? (x0 + x1) / 2 : x0 + (x1 - x0) * (k + 0.5f) / n; };
  dl->AddRectFilled({x0, y0}, {x1, y0 + chart_h}, IM_COL32(40, 42, 48, 255));
  const float col_w = std::max(2.0f, (x1 - x0) / n);
  dl->AddRectFilled({x_of(current) - col_w / 2, y0}, {x_of(current) + col_w / 2, marks_y + 6}, IM_COL32(255, 255, 255, 28));
  auto curve = [&](auto value, ImU32 col) {
    for (int k = 0; k < n; ++k) {
      const ImVec2 p{x_of(k), y0 + chart_h - 2 - static_cast<float>(value(marks[static_cast<size_t>(k)])) * (chart_h - 4)};
      if (k > 0) {
        const auto& prev = marks[static_cast<size_t>(k - 1)];
        dl->AddLine({x_of(k - 1), y0 + chart_h - 2 - static_cast<float>(value(prev)) * (chart_h - 4)}, p, col, 1.5f);
      }
      dl->AddCircleFilled(p, 2.0f, col, 8);
    }
  };
  curve([](const engine::StepMarks& m) { return m.p_goal_room; }, u32(kTeacher));
  curve([](const engine::StepMarks& m) { return m.p_stop; }, u32(kHighlight));
  for (int k = 0; k < n; ++k) {
    const engine::StepMarks& m = marks[static_cast<size_t>(k)];
    float x = x_of(k) - 9;
    if (m.parted) dl->AddTriangleFilled({x, marks_y - 4}, {x + 6, marks_y - 4}, {x + 3, marks_y + 3}, u32(kWrong));
    x += 6;
    if (m.wrong_merge) dl->AddCircleFilled({x + 3, marks_y}, 3.0f, u32(kWrong), 10);
    x += 6;
    if (m.split) dl->AddCircleFilled({x + 3, marks_y}, 3.0f, u32(kSplit), 10);
    x += 6;
    if (m.mask_forced) dl->AddRectFilled({x, marks_y - 3}, {x + 5, marks_y + 3}, u32(kMasked));
  }
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  if (ImGui::IsWindowHovered() && mouse.x >= x0 && mouse.x < x1 && mouse.y >= y0 && mouse.y <= marks_y + 6) {
    const int k = std::clamp(static_cast<int>((mouse.x - x0) / (x1 - x0) * n), 0, n - 1);
    const engine::StepMarks& m = marks[static_cast<size_t>(k)];
    std::string tip = "step " + std::to_string(k + 1);
    char t[96];
    std::snprintf(t, sizeof t, "\np(STOP) %.2f   p(room is the goal type) %.2f", m.p_stop, m.p_goal_room);
    tip += t;
    if (m.parted) tip += "\nparted from the teacher";
    if (m.wrong_merge) tip += "\nwrong merge: joined a room of another true room";
    if (m.split) tip += "\nsplit: a second node for a true room";
    if (m.mask_forced) tip += "\na mask forced the choice";
    ImGui::SetTooltip("%s", tip.c_str());
  }
}

}  // namespace

void draw_timeline_panel(const EpisodeView& view, UiState& ui, const PanelRect& panel, bool keyboard) {
  const int n = view.steps();
  ImDrawList* dl = begin_panel("##timeline", "", panel);
  // the strip's legend on the left, over the buttons
  const float strip_y = panel.y + 5;
  text_at(dl, {panel.x + kPanelPad, strip_y}, u32(kHighlight), "p(STOP)");
  text_at(dl, {panel.x + kPanelPad + 62, strip_y}, u32(kTeacher), "p(goal room)");
  ImGui::SetCursorScreenPos({panel.x + kPanelPad, panel.y + 42});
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
  {  // the strip chart lines up with the slider: step k over its k-th n-th
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const float grab = ImGui::GetStyle().GrabMinSize;  // the slider's ends are half a grab in
    draw_strip(dl, view, std::clamp(ui.step, 0, std::max(0, n - 1)), a.x + grab / 2, b.x - grab / 2, strip_y);
    // what the marks mean, right of the strip, in the marks' own colours
    float mx = b.x + 8;
    const float my = strip_y + 22;
    for (const auto& [word, col] : {std::pair{"off-teacher", kWrong}, std::pair{"merge", kWrong}, std::pair{"split", kSplit},
                                    std::pair{"mask", kMasked}}) {
      if (mx + ImGui::CalcTextSize(word).x > panel.x + panel.w - kPanelPad) break;
      text_at(dl, {mx, my}, u32(col == kMasked ? kDimText : col), word);
      mx += ImGui::CalcTextSize(word).x + 6;
    }
  }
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
