#include "ui/debugger_frame.h"

#include <algorithm>
#include <filesystem>

#include "ui/action_scores_panel.h"
#include "ui/config_panel.h"
#include "ui/draw_util.h"
#include "ui/episode_browser_panel.h"
#include "ui/header_panel.h"
#include "ui/map_panel.h"
#include "ui/panorama_panel.h"
#include "ui/perception_panel.h"
#include "ui/scene_graph_panel.h"
#include "ui/timeline_panel.h"

namespace toponav::ui {

FrameLayout frame_layout(const FrameInput& in, float width, float height) {
  return compute_layout(width, height, in.list != nullptr || in.sidebar, in.view_count);
}

void draw_frame(const FrameInput& in, UiState& ui, float width, float height) {
  const FrameLayout l = frame_layout(in, width, height);
  reset_labels();
  if (l.sidebar) {
    set_panel_view(0);
    if (in.list) {
      draw_episode_browser_panel(*in.list, ui, l.browser);
    } else {
      begin_panel("##browser", "Episodes", l.browser);
      ImGui::TextWrapped("Live mode: click a candidate (panorama marker or score bar) to override the agent's action "
                         "there; the branch continues from it, shown beside the one it forked from. '>' past the last "
                         "step steps the agent; 're-run' runs the episode with the spec below.");
      end_panel();
    }
    draw_config_panel(ui, l.config);
  }
  if (in.list && ui.confusion_large && l.view_count > 0) {  // the matrix in place of the episode views
    const PanelRect& a = l.views[0].header;
    const PanelRect& b = l.views[l.view_count - 1].timeline;
    draw_confusion_panel(*in.list, ui, {a.x, a.y, b.x + b.w - a.x, b.y + b.h - a.y});
    return;
  }
  for (int i = 0; i < l.view_count; ++i) {
    if (!in.views[i] || !in.views[i]->trace || in.views[i]->trace->steps.empty()) continue;
    EpisodeView v = *in.views[i];
    v.step = std::clamp(ui.step, 0, v.steps() - 1);
    set_panel_view(i);
    const EpisodeLayout& e = l.views[i];
    const bool had_click = ui.clicked_candidate.has_value();
    draw_header_panel(v, e.header);
    draw_panorama_panel(v, ui, e.panorama);
    draw_action_scores_panel(v, ui, e.scores);
    draw_perception_panel(v, ui, e.perception);
    draw_map_panel(v, ui, e.map);
    draw_scene_graph_panel(v, ui, e.graph);
    draw_timeline_panel(v, ui, e.timeline, i == 0);
    if (!had_click && ui.clicked_candidate) ui.clicked_view = i;
  }
  set_panel_view(0);

}

std::array<float, 3> frame_background() { return {kPanelBg.r / 255.0f, kPanelBg.g / 255.0f, kPanelBg.b / 255.0f}; }

void apply_style() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0.0f;
  s.WindowBorderSize = 1.0f;
  s.FrameRounding = 2.0f;
  s.Colors[ImGuiCol_Border] = ImVec4(0.25f, 0.26f, 0.29f, 1.0f);
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  ImGuiIO& io = ImGui::GetIO();
  if (io.Fonts->Fonts.empty() && std::filesystem::exists(font)) io.Fonts->AddFontFromFileTTF(font, 14.0f);
}

}  // namespace toponav::ui
