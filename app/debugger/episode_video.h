#pragma once
/// @file
/// @brief Episode videos: an H.264 MP4 whose encoding runs on a thread of its own behind a small
/// bounded queue, so the next frame renders while the last one encodes, and the loop that turns
/// a trace into PNG frames and/or such a video (`render`, and `bench`'s end-to-end figure).
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <thread>
#include <vector>

#include "app/debugger/trace_frames.h"
#include "core/output_path.h"

namespace toponav::app {

/// @brief A frame as render writes it into its folder ("frame_%04d.png", more digits past 9999):
/// what an existing frames folder may hold to count as toponav's (core/output_path.h).
inline const toponav::OutputEntry kFrameFile = toponav::OutputEntry::file("frame_+([0-9]).png", toponav::OutputKind::kPng);

class H264Encoder;

/// @brief Frames, panoramas and the encoder's pictures are megabyte buffers allocated per frame
/// or per video (x264 allocates its own per encoder); above glibc's mmap threshold each comes
/// back as fresh pages, and the page faults cost more than drawing the frame. Call once per
/// process that renders videos: such blocks then stay in the heap for the run.
void keep_frame_buffers_in_heap();

/// @brief An H.264 MP4 (app/debugger/h264_encoder.h) written to a temp file next to `out` and renamed into place by close();
/// dropped without close(), the temp file is removed.
class VideoFile {
 public:
  /// @throws sim::Error naming `out` when no H.264 writer opens
  VideoFile(const std::filesystem::path& out, int width, int height, double fps);
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  /// @brief Queues a copy of an 8-bit BGR frame (blocks while `kQueue` frames wait).
  void write(const cv::Mat& bgr);
  /// @brief Waits for the queue, finishes the file and renames it into place.
  /// @throws sim::Error naming the video when encoding or the rename failed
  void close();
  /// @brief Lets the encoder thread finish the file (x264 encodes its look-ahead frames, up to 40,
  /// only now) and rename it while the caller goes on; wait() then returns or throws as close().
  void close_async();
  void wait();

  static constexpr int kQueue = 3;  //!< frames in flight: enough to overlap, little memory (2.7 MB each)

 private:
  void encode_loop();
  std::filesystem::path out_, tmp_;
  std::unique_ptr<H264Encoder> writer_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<cv::Mat> free_, queued_;  //!< reused frame buffers; queued_ in order
  bool stop_ = false, closed_ = false, finish_ = false;
  std::string error_;                   //!< what the encoder thread caught
  std::thread encoder_;
};

/// @brief Renders steps [first, last] of `trace` into `frames_dir` (frame_%04d.png; none when
/// empty) and/or `video` (none when empty) at `fps`; `t0` is when the command started (for
/// time to first frame). With `pending`, the video is left finishing there (after waiting for
/// the one it held); without, it is finished before returning. `tween` ≥ 1: video frames per
/// step (`render --tween`): the step's own frame, then tween − 1 in-between frames whose panorama
/// is seen from points along the hop to the chosen candidate (other panels as the step's); the
/// last step (and a STOP) is held; the video plays at fps × tween, so it lasts as long.
/// @brief Finishing a video overlaps with what comes next (the next episode of `render --results`):
/// the previous video is waited for when the next one is finished, and at the end.
struct PendingVideo {
  std::unique_ptr<VideoFile> video;
  void wait() {
    if (video) video->wait();
    video.reset();
  }
};

RenderTimings render_trace(HeadlessRenderer& r, const engine::Trace& trace, std::shared_ptr<const sim::Building> building,
                           const engine::Outcome* outcome, int first, int last, const std::filesystem::path& frames_dir,
                           const std::filesystem::path& video, double fps, std::chrono::steady_clock::time_point t0,
                           PendingVideo* pending = nullptr, int tween = 1);

/// @brief One side of a side-by-side render: a trace, its building (may be null), its outcome (may
/// be null) and the label its header shows ("recorded", "override @3 -> a1b2c3d4", "A: G,P,M").
struct SideBySide {
  const engine::Trace* trace = nullptr;
  std::shared_ptr<const sim::Building> building;
  const engine::Outcome* outcome = nullptr;
  std::string label;
};

/// @brief Two traces side by side, synchronised by step (the shorter one held at its last step),
/// exactly as `gui` draws two views: frame_%04d.png per step into `frames_dir` (none when empty)
/// and/or an MP4 at `fps`.
RenderTimings render_side_by_side(HeadlessRenderer& r, const SideBySide& a, const SideBySide& b,
                                  const std::filesystem::path& frames_dir, const std::filesystem::path& video, double fps,
                                  std::chrono::steady_clock::time_point t0);

}  // namespace toponav::app
