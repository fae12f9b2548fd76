#pragma once
/// @file
/// @brief An H.264 MP4 encoder on Debian's FFmpeg libraries (libavcodec's libx264, libavformat's
/// MP4 muxer, libswscale's BGR → YUV 4:2:0), with a chosen x264 preset: OpenCV's VideoWriter
/// offers none, and its `medium` cost more per 1280×720 frame than drawing the frame.
/// Single-threaded use; its header names no FFmpeg type.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace toponav::app {

struct H264Settings {
  std::string preset = "veryfast";  //!< x264 preset (ultrafast … veryslow)
  int crf = 23;                     //!< x264 constant rate factor: lower is better and larger
  int threads = 1;                  //!< x264 threads (the renderer has the other core)
};

class H264Encoder {
 public:
  /// @brief Opens `file` (an MP4, written as frames come) for frames of `width`×`height`
  /// (an odd size loses its last column or row: 4:2:0 needs even ones) at `fps`.
  /// `name` is what errors call the file ("" = `file`; a temp file's final name).
  /// @throws sim::Error "<name>: <problem>" when no H.264 encoder opens or the file cannot be made
  H264Encoder(const std::filesystem::path& file, int width, int height, double fps, const H264Settings& settings = {},
              const std::filesystem::path& name = {});
  ~H264Encoder();
  H264Encoder(const H264Encoder&) = delete;
  H264Encoder& operator=(const H264Encoder&) = delete;

  /// @brief Encodes one 8-bit BGR frame of the size given (rows `stride` bytes apart).
  /// @throws sim::Error naming the file
  void write(const uint8_t* bgr, size_t stride);
  /// @brief Flushes the encoder's look-ahead and writes the MP4's index. Call once; without it
  /// the file is incomplete (the caller removes it). @throws sim::Error naming the file
  void finish();
  int frames() const { return frames_; }

 private:
  struct State;
  std::unique_ptr<State> s_;
  std::filesystem::path file_;
  int frames_ = 0;
};

}  // namespace toponav::app
