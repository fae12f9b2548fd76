#pragma once
/// @file
/// @brief Dear ImGui's OpenGL 3 renderer and the debugger's textures for whichever GL context is
/// current (an OSMesa buffer or a GLFW window). GL stays inside gl_renderer.cpp, reached through
/// the loader, because a direct libGL call would bypass OSMesa (STACK.md).
#include <opencv2/core.hpp>

#include "ui/episode_view.h"

namespace toponav::app {

/// @brief A context's `get proc address` (OSMesaGetProcAddress, glfwGetProcAddress).
/// It returns a generic function pointer, as both do and as ImGui's GL loader calls it (calling
/// through any other function type is undefined behaviour; UBSan's -fsanitize=function says so).
using GlProc = void (*)();
using GlProcLoader = GlProc (*)(const char* name);

class GlRenderer {
 public:
  /// @brief Loads GL through `loader` and initialises ImGui's renderer backend; an ImGui context
  /// must exist and a GL ≥ 3.3 context be current.
  /// @throws sim::Error("gl", ...) when the loader or the backend fails
  explicit GlRenderer(GlProcLoader loader);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  /// @brief Uploads an 8-bit BGR (or BGRA) image; reuses `t`'s texture when it has one.
  void upload(const cv::Mat& image, ui::Texture& t);
  /// @brief Uploads a tightly packed 8-bit RGB buffer of `width` × `height` px as it is (a
  /// panorama straight from the ray caster: no colour conversion per frame).
  void upload_rgb(const uint8_t* rgb, int width, int height, ui::Texture& t);
  void release(ui::Texture& t);

  /// @brief Before ImGui::NewFrame (builds the font texture on the first call).
  void new_frame();
  /// @brief ImGui::Render, then clears a `width` × `height` framebuffer and draws the frame.
  void render(int width, int height);
  /// @brief Waits for GL and reads the framebuffer as 8-bit BGR, top row first. The image shares
  /// a buffer reused by the next call (clone() to keep it): fresh megabyte buffers per frame cost
  /// more in page faults than the whole ImGui frame.
  cv::Mat read_pixels(int width, int height);

 private:
  void (*finish_)() = nullptr;  //!< glFinish, absent from ImGui's stripped loader
  cv::Mat upload_rgba_, read_bgr_, frame_;  //!< reused buffers (see read_pixels)
};

}  // namespace toponav::app
