#include "ui/config_panel.h"

#include "ui/draw_util.h"

namespace toponav::ui {

std::string UiState::spec() const {
  std::string s;
  auto add = [&](const char* part) { s += (s.empty() ? "" : ",") + std::string(part); };
  if (cfg_g) add(cfg_g_oracle ? "G*" : "G");
  if (cfg_p) add(cfg_p_oracle ? "P*" : "P");
  if (cfg_m) add("M");
  return s.empty() ? "baseline" : s;
}

void draw_config_panel(UiState& ui, const PanelRect& panel) {
  begin_panel("##config", "Config (live mode)", panel);
  ImGui::Checkbox("G subgoal", &ui.cfg_g);
  ImGui::SameLine();
  ImGui::Checkbox("G*##g", &ui.cfg_g_oracle);
  ImGui::Checkbox("P stop mask", &ui.cfg_p);
  ImGui::SameLine();
  ImGui::Checkbox("P*##p", &ui.cfg_p_oracle);
  ImGui::Checkbox("M exploration", &ui.cfg_m);
  ImGui::SetNextItemWidth(panel.w * 0.45f);
  ImGui::SliderInt("top-k", &ui.top_k, 1, 10);
  ImGui::RadioButton("15 steps", &ui.max_steps, 15);
  ImGui::SameLine();
  ImGui::RadioButton("50 steps", &ui.max_steps, 50);
  ImGui::Text("spec: %s", ui.spec().c_str());
  if (!ui.live) ImGui::BeginDisabled();
  if (ImGui::Button("re-run episode")) ui.rerun = true;
  if (!ui.live) {
    ImGui::EndDisabled();
    ImGui::TextDisabled("(needs --buildings + --episodes)");
  }
  end_panel();
}

}  // namespace toponav::ui
