#include "app/debugger/episode_video.h"

#include "core/interrupt.h"

#include <malloc.h>

#include <cstdio>

#include "core/atomic_file.h"
#include "app/debugger/h264_encoder.h"
#include "ui/image_output.h"
#include "sim/error.h"

namespace toponav::app {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

void keep_frame_buffers_in_heap() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

VideoFile::VideoFile(const fs::path& out, int width, int height, double fps) : out_(out) {
  tmp_ = toponav::make_temp_file_beside(out, ".mp4");  // the writer picks the container by extension
  try {
    writer_ = std::make_unique<H264Encoder>(tmp_, width, height, fps, H264Settings{}, out);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp_, ec);  // the destructor does not run for a constructor that throws
    toponav::forget_temp_path(tmp_);
    throw;
  }
  free_.resize(kQueue);
  encoder_ = std::thread([this] { encode_loop(); });
}

VideoFile::~VideoFile() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (encoder_.joinable()) encoder_.join();
  if (!closed_) {
    writer_.reset();
    std::error_code ec;
    fs::remove(tmp_, ec);
    toponav::forget_temp_path(tmp_);
  }
}

void VideoFile::encode_loop() {
  for (;;) {
    cv::Mat frame;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || !queued_.empty(); });
      if (queued_.empty()) break;  // stop_ and drained
      frame = queued_.front();
    }
    try {
      if (error_.empty()) writer_->write(frame.data, frame.step);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mu_);
      error_ = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      queued_.erase(queued_.begin());
      free_.push_back(frame);
    }
    cv_.notify_all();
  }
  if (!finish_) return;  // dropped: the destructor removes the temp file
  if (error_.empty()) {
    try {
      writer_->finish();
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }
  writer_.reset();
  std::string error;  // the whole one-line message, path first
  if (error_.empty()) {
    try {
      toponav::commit_file(tmp_, out_);
    } catch (const std::exception& e) {
      error = e.what();
    }
  } else {
    error = error_.rfind(out_.string() + ":", 0) == 0 ? error_ : out_.string() + ": video encoding failed: " + error_;
  }
  std::lock_guard<std::mutex> lock(mu_);
  error_ = error;
  closed_ = error.empty();
}

void VideoFile::write(const cv::Mat& bgr) {
  cv::Mat slot;
  {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return !free_.empty(); });
    slot = free_.back();
    free_.pop_back();
  }
  bgr.copyTo(slot);  // outside the lock: the encoder keeps going meanwhile
  {
    std::lock_guard<std::mutex> lock(mu_);
    queued_.push_back(slot);
  }
  cv_.notify_all();
}

void VideoFile::close_async() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    finish_ = true;
    stop_ = true;
  }
  cv_.notify_all();
}

void VideoFile::wait() {
  if (encoder_.joinable()) encoder_.join();
  if (!closed_) throw sim::Error("", error_.empty() ? out_.string() + ": video not finished" : error_);
}

void VideoFile::close() {
  close_async();
  wait();
}

RenderTimings render_trace(HeadlessRenderer& r, const engine::Trace& trace, std::shared_ptr<const sim::Building> building,
                           const engine::Outcome* outcome, int first, int last, const fs::path& frames_dir,
                           const fs::path& video, double fps, Clock::time_point t0, PendingVideo* pending, int tween) {
  RenderTimings t;
  TraceFrames frames(r, trace, std::move(building), outcome);
  std::unique_ptr<VideoFile> v;
  if (!video.empty()) v = std::make_unique<VideoFile>(video, r.width(), r.height(), fps * tween);
  // the frames in order: (step, fraction of its hop); in-between ones go to the video only
  std::vector<std::pair<int, double>> seq;
  for (int k = first; k <= last; ++k)
    for (int j = 0; j < (v ? tween : 1); ++j) {
      const bool moves = k + 1 < frames.steps() && trace.steps[static_cast<size_t>(k)].chosen >= 0;
      seq.emplace_back(k, moves ? static_cast<double>(j) / tween : 0.0);  // the last step is held
    }
  for (size_t i = 0; i < seq.size(); ++i) {
    toponav::throw_if_interrupted(frames_dir.empty() ? video.string() : frames_dir.string());
    const auto [k, hop] = seq[i];
    const bool own = i == 0 || seq[i - 1].first != k;  // the step's own frame (PNG too)
    const auto d0 = Clock::now();
    const int next = i + 1 < seq.size() ? seq[i + 1].first : -1;
    const cv::Mat img = frames.frame_between(k, hop, next, next >= 0 ? seq[i + 1].second : 0.0);
    t.draw += std::chrono::duration<double>(Clock::now() - d0).count();
    if (i == 0) t.first_frame = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto e0 = Clock::now();
    if (own && !frames_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.png", k);
      ui::write_png_atomically(img, frames_dir / name);
    }
    if (v) {
      v->write(img);  // waits only when the encoder is kQueue frames behind
      ++t.video_frames;
    }
    t.encode += std::chrono::duration<double>(Clock::now() - e0).count();
    t.frames += own ? 1 : 0;
  }
  const auto f0 = Clock::now();
  if (v && pending) {
    pending->wait();  // at most one video finishing behind the one being drawn
    v->close_async();
    pending->video = std::move(v);
  } else if (v) {
    v->close();
  }
  t.finish = std::chrono::duration<double>(Clock::now() - f0).count();
  return t;
}

RenderTimings render_side_by_side(HeadlessRenderer& r, const SideBySide& a, const SideBySide& b, const fs::path& frames_dir,
                                  const fs::path& video, double fps, Clock::time_point t0) {
  RenderTimings t;
  TraceFrames fa(r, *a.trace, a.building, a.outcome), fb(r, *b.trace, b.building, b.outcome);
  std::unique_ptr<VideoFile> v;
  if (!video.empty()) v = std::make_unique<VideoFile>(video, r.width(), r.height(), fps);
  const int n = std::max(fa.steps(), fb.steps());
  for (int k = 0; k < n; ++k) {
    toponav::throw_if_interrupted(frames_dir.empty() ? video.string() : frames_dir.string());
    const auto d0 = Clock::now();
    // each view at step k, held at its last step when it is the shorter one (as the window does)
    ui::EpisodeView va = fa.view(std::min(k, fa.steps() - 1)), vb = fb.view(std::min(k, fb.steps() - 1));
    va.label = a.label;
    vb.label = b.label;
    ui::UiState ui;
    ui.step = k;
    ui::FrameInput in;
    in.views[0] = &va;
    in.views[1] = &vb;
    in.view_count = 2;
    const cv::Mat img = r.render(in, ui);
    t.draw += std::chrono::duration<double>(Clock::now() - d0).count();
    if (k == 0) t.first_frame = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto e0 = Clock::now();
    if (!frames_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.png", k);
      ui::write_png_atomically(img, frames_dir / name);
    }
    if (v) v->write(img), ++t.video_frames;
    t.encode += std::chrono::duration<double>(Clock::now() - e0).count();
    ++t.frames;
  }
  const auto f0 = Clock::now();
  if (v) v->close();
  t.finish = std::chrono::duration<double>(Clock::now() - f0).count();
  return t;
}

}  // namespace toponav::app
