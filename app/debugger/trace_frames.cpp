#include "app/debugger/trace_frames.h"

namespace toponav::app {

TraceFrames::TraceFrames(HeadlessRenderer& renderer, const engine::Trace& trace,
                         std::shared_ptr<const sim::Building> building, const engine::Outcome* outcome)
    : renderer_(renderer), trace_(trace), outcome_(outcome),
      images_(renderer.gl(), std::move(building), trace.pano_width, trace.pano_height) {}

ui::EpisodeView TraceFrames::view(int k, ui::PanoOverlay overlay, double hop) {
  ui::EpisodeView v;
  v.trace = &trace_;
  v.step = k;
  v.hop = hop;
  v.outcome = outcome_;
  images_.fill(v, overlay);
  return v;
}

cv::Mat TraceFrames::frame(int k, ui::PanoOverlay overlay, int prefetch) {
  const ui::EpisodeView v = view(k, overlay);
  if (prefetch >= 0 && prefetch < steps()) images_.prefetch(trace_.steps[static_cast<size_t>(prefetch)]);
  return draw(v, overlay);
}

cv::Mat TraceFrames::frame_between(int k, double hop, int prefetch, double prefetch_hop) {
  const ui::EpisodeView v = view(k, ui::PanoOverlay::kNone, hop);
  if (prefetch >= 0 && prefetch < steps()) images_.prefetch(trace_.steps[static_cast<size_t>(prefetch)], prefetch_hop);
  return draw(v, ui::PanoOverlay::kNone);
}

cv::Mat TraceFrames::draw(const ui::EpisodeView& v, ui::PanoOverlay overlay) {
  const int k = v.step;
  ui::UiState ui;
  ui.step = k;
  ui.overlay = overlay;
  ui::FrameInput in;
  in.views[0] = &v;
  return renderer_.render(in, ui);
}

}  // namespace toponav::app
