#pragma once
/// @file
/// @brief The debugger's frames without a display: an ImGui context drawing into an OSMesa
/// buffer, read back as images (the `render` subcommand and the tests).
#include <memory>
#include <opencv2/core.hpp>

#include "app/debugger/gl_renderer.h"
#include "app/debugger/offscreen_context.h"
#include "ui/debugger_frame.h"

namespace toponav::app {

class HeadlessRenderer {
 public:
  /// @brief A `width` × `height` px frame buffer with its own ImGui context (made current).
  /// @throws sim::Error when OSMesa or GL cannot be set up
  explicit HeadlessRenderer(int width = 1280, int height = 720);
  ~HeadlessRenderer();
  HeadlessRenderer(const HeadlessRenderer&) = delete;
  HeadlessRenderer& operator=(const HeadlessRenderer&) = delete;

  GlRenderer& gl() { return *gl_; }
  int width() const { return width_; }
  int height() const { return height_; }

  /// @brief Draws `in` and returns the frame as 8-bit BGR, in a buffer the next call reuses
  /// (clone() to keep it). Intents the panels leave in `ui` are kept for the caller.
  cv::Mat render(const ui::FrameInput& in, ui::UiState& ui);

 private:
  int width_, height_;
  struct ImGuiContextDeleter {
    void operator()(ImGuiContext* c) const;
  };
  std::unique_ptr<ImGuiContext, ImGuiContextDeleter> imgui_;
  std::unique_ptr<OffscreenContext> context_;
  std::unique_ptr<GlRenderer> gl_;
  bool warm_ = false;
};

}  // namespace toponav::app
