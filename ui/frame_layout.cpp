#include "ui/frame_layout.h"

namespace toponav::ui {
namespace {

// One episode's panels inside `r`: header on top, timeline at the bottom; the panorama (2:1)
// over scores and perception on the left, map over scene graph on the right.
EpisodeLayout split_view(const PanelRect& r, bool compact) {
  EpisodeLayout l;
  const float header_h = 44.0f, timeline_h = 76.0f;  // the strip chart over the buttons
  l.header = {r.x, r.y, r.w, header_h};
  l.timeline = {r.x, r.y + r.h - timeline_h, r.w, timeline_h};
  const float body_y = r.y + header_h, body_h = r.h - header_h - timeline_h;
  // The panorama's width follows from its 2:1 image and ~half the body height.
  float left_w = compact ? r.w : r.w * 0.58f;
  float pano_h = left_w / 2.0f + kTitleHeight + 2 * kPanelPad;
  const float cap = compact ? 0.42f : 0.55f;  // side by side leaves the lower panels more room
  if (pano_h > body_h * cap) pano_h = body_h * cap;
  l.panorama = {r.x, body_y, left_w, pano_h};
  const float lower_y = body_y + pano_h, lower_h = body_h - pano_h;
  if (compact) {
    // side by side: scores | perception under the panorama, map | graph below those
    const float half = lower_h / 2.0f;
    l.scores = {r.x, lower_y, r.w / 2, half};
    l.perception = {r.x + r.w / 2, lower_y, r.w / 2, half};
    l.map = {r.x, lower_y + half, r.w / 2, lower_h - half};
    l.graph = {r.x + r.w / 2, lower_y + half, r.w / 2, lower_h - half};
    return l;
  }
  l.scores = {r.x, lower_y, left_w * 0.5f, lower_h};
  l.perception = {r.x + left_w * 0.5f, lower_y, left_w * 0.5f, lower_h};
  const float right_x = r.x + left_w, right_w = r.w - left_w;
  const float map_h = body_h * 0.5f;
  l.map = {right_x, body_y, right_w, map_h};
  l.graph = {right_x, body_y + map_h, right_w, body_h - map_h};
  return l;
}

}  // namespace

FrameLayout compute_layout(float width, float height, bool sidebar, int view_count) {
  FrameLayout f;
  f.sidebar = sidebar;
  f.view_count = view_count < 2 ? 1 : 2;
  float x0 = 0.0f;
  if (sidebar) {
    const float w = width * 0.25f;
    f.browser = {0, 0, w, height * 0.68f};
    f.config = {0, height * 0.68f, w, height - height * 0.68f};
    x0 = w;
  }
  const float w = width - x0;
  if (f.view_count == 1) {
    f.views[0] = split_view({x0, 0, w, height}, false);
  } else {
    f.views[0] = split_view({x0, 0, w / 2, height}, true);
    f.views[1] = split_view({x0 + w / 2, 0, w - w / 2, height}, true);
  }
  return f;
}

}  // namespace toponav::ui
