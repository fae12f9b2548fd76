#pragma once
/// @file
/// @brief The frames of one trace, rendered headlessly: the one function `render` (PNG per step,
/// one frame, a video) and the tests share.
#include <memory>
#include <opencv2/core.hpp>

#include "app/debugger/headless_renderer.h"
#include "app/debugger/step_images.h"
#include "engine/metrics.h"
#include "engine/trace.h"

namespace toponav::app {

/// @brief Frames of one episode view. Keeps references to the renderer, the trace and the outcome.
class TraceFrames {
 public:
  /// @param building may be null (placeholders); @param outcome may be null
  TraceFrames(HeadlessRenderer& renderer, const engine::Trace& trace, std::shared_ptr<const sim::Building> building,
              const engine::Outcome* outcome = nullptr);
  /// @brief The frame of step `k` (0-based) as 8-bit BGR, `renderer.width()` × `height()`, in
  /// the renderer's reused buffer (clone() to keep it). `prefetch`: a step whose panorama is ray
  /// cast on a worker thread while this frame draws (the next one of a video); -1 = none.
  cv::Mat frame(int k, ui::PanoOverlay overlay = ui::PanoOverlay::kNone, int prefetch = -1);
  /// @brief An in-between frame of a video: step k's panels, the panorama `hop` (0..1) along
  /// the hop to its chosen candidate; `prefetch` / `prefetch_hop` as frame()'s.
  cv::Mat frame_between(int k, double hop, int prefetch = -1, double prefetch_hop = 0.0);
  int steps() const { return static_cast<int>(trace_.steps.size()); }
  /// @brief The view of step k with its images (for callers composing their own FrameInput).
  ui::EpisodeView view(int k, ui::PanoOverlay overlay = ui::PanoOverlay::kNone, double hop = 0.0);

 private:
  cv::Mat draw(const ui::EpisodeView& v, ui::PanoOverlay overlay);
  HeadlessRenderer& renderer_;
  const engine::Trace& trace_;
  const engine::Outcome* outcome_;
  StepImages images_;
};

/// @brief Seconds spent per phase while rendering (docs/benchmarks.md).
struct RenderTimings {
  int frames = 0;
  double first_frame = 0;  //!< s from the start of the command to the first frame in memory
  double total = 0;        //!< s
  double encode = 0;       //!< s in PNG encoding and waiting for the video encoder's queue
  double finish = 0;       //!< s finishing the video (the encoder's last frames, the file)
  double draw = 0;         //!< s producing frames (panorama, panels, read-back)
  int video_frames = 0;    //!< frames in the video (steps × --tween)
};

}  // namespace toponav::app
