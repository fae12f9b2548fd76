#include "app/debugger/gl_renderer.h"

#include <imgui.h>

#include <type_traits>

#include <opencv2/imgproc.hpp>

#include "imgui_impl_opengl3.h"
#include "imgui_impl_opengl3_loader.h"
#include "sim/error.h"
#include "ui/debugger_frame.h"

#ifndef GL_RGB
#define GL_RGB 0x1907  // not in ImGui's stripped loader
#endif
#ifndef GL_BGR
#define GL_BGR 0x80E0  // not in ImGui's stripped loader
#endif
#ifndef GL_UNPACK_ALIGNMENT
#define GL_UNPACK_ALIGNMENT 0x0CF5  // not in ImGui's stripped loader
#endif

namespace toponav::app {

GlRenderer::GlRenderer(GlProcLoader loader) {
  static_assert(std::is_same_v<GL3WGetProcAddressProc, GlProcLoader>, "the loader's type is ImGui's");
  if (imgl3wInit2(loader) != 0)
    throw sim::Error("gl", "cannot load OpenGL functions");
  finish_ = loader("glFinish");
  if (!finish_) throw sim::Error("gl", "no glFinish");
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) throw sim::Error("gl", "ImGui OpenGL3 backend failed to initialise");
}

GlRenderer::~GlRenderer() { ImGui_ImplOpenGL3_Shutdown(); }

namespace {

/// (Re)fills texture t (created on first use) with width × height pixels of `format`.
void fill_texture(const void* pixels, int width, int height, GLenum format, ui::Texture& t) {
  GLuint id = static_cast<GLuint>(reinterpret_cast<intptr_t>(t.id));
  if (id == 0) glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, width, height, 0, format, GL_UNSIGNED_BYTE, pixels);
  t.id = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(id));
  t.width = width;
  t.height = height;
}

}  // namespace

void GlRenderer::upload(const cv::Mat& image, ui::Texture& t) {
  cv::Mat& rgba = upload_rgba_;
  cv::cvtColor(image, rgba, image.channels() == 4 ? cv::COLOR_BGRA2RGBA : cv::COLOR_BGR2RGBA);
  fill_texture(rgba.data, rgba.cols, rgba.rows, GL_RGBA, t);
}

void GlRenderer::upload_rgb(const uint8_t* rgb, int width, int height, ui::Texture& t) {
  fill_texture(rgb, width, height, GL_RGB, t);
}

void GlRenderer::release(ui::Texture& t) {
  GLuint id = static_cast<GLuint>(reinterpret_cast<intptr_t>(t.id));
  if (id) glDeleteTextures(1, &id);
  t = {};
}

void GlRenderer::new_frame() { ImGui_ImplOpenGL3_NewFrame(); }

void GlRenderer::render(int width, int height) {
  ImGui::Render();
  glViewport(0, 0, width, height);
  const auto bg = ui::frame_background();
  glClearColor(bg[0], bg[1], bg[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

cv::Mat GlRenderer::read_pixels(int width, int height) {
  finish_();
  read_bgr_.create(height, width, CV_8UC3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_BGR, GL_UNSIGNED_BYTE, read_bgr_.data);  // OpenCV's order: no conversion pass
  cv::flip(read_bgr_, frame_, 0);  // GL's rows are bottom-up
  return frame_;
}

}  // namespace toponav::app
