#pragma once
/// @file
/// @brief Where each panel goes in a frame. Fixed proportions of the display so a headless frame
/// and a window of the same size put every pixel in the same place (tests rely on it).
#include <imgui.h>

namespace toponav::ui {

/// @brief A screen rectangle, px, origin top-left.
struct PanelRect {
  float x = 0, y = 0, w = 0, h = 0;
  ImVec2 min() const { return {x, y}; }
  ImVec2 max() const { return {x + w, y + h}; }
  bool contains(float px, float py) const { return px >= x && py >= y && px < x + w && py < y + h; }
  /// @brief This rectangle shrunk by `m` px on every side.
  PanelRect inset(float m) const { return {x + m, y + m, w - 2 * m, h - 2 * m}; }
};

/// @brief The panels of one episode view.
struct EpisodeLayout {
  PanelRect header, panorama, scores, perception, map, graph, timeline;
};

/// @brief A whole frame: an optional sidebar (browser over config) and one or two episode views.
struct FrameLayout {
  bool sidebar = false;
  PanelRect browser, config;
  EpisodeLayout views[2];
  int view_count = 1;
};

/// @brief Splits a display of `width` × `height` px. The sidebar takes a quarter of the width;
/// two views sit side by side and share the timeline height.
FrameLayout compute_layout(float width, float height, bool sidebar, int view_count);

/// @brief Height of a panel's title line, px (panels draw their own titles).
inline constexpr float kTitleHeight = 18.0f;
/// @brief Inner margin of every panel, px.
inline constexpr float kPanelPad = 6.0f;

/// @brief The drawing area of a panel below its title.
inline PanelRect content_rect(const PanelRect& r) {
  return {r.x + kPanelPad, r.y + kTitleHeight + kPanelPad, r.w - 2 * kPanelPad, r.h - kTitleHeight - 2 * kPanelPad};
}

}  // namespace toponav::ui
