#pragma once
/// @file
/// @brief An OSMesa (software GL) context drawing into a buffer of our own: the headless path.
/// OSMesa types stay in the .cpp (STYLE.md: third-party headers out of public headers).
#include <memory>
#include <vector>

#include "app/debugger/gl_renderer.h"

namespace toponav::app {

class OffscreenContext {
 public:
  /// @brief A GL 3.3 core context of `width` × `height` px, made current.
  /// @throws sim::Error("osmesa", ...) when OSMesa cannot create or bind it
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  /// @brief OSMesaGetProcAddress, for GlRenderer.
  static GlProcLoader proc_loader();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
};

}  // namespace toponav::app
