#include "app/debugger/headless_renderer.h"

#include <imgui.h>

namespace toponav::app {

void HeadlessRenderer::ImGuiContextDeleter::operator()(ImGuiContext* c) const { ImGui::DestroyContext(c); }

HeadlessRenderer::HeadlessRenderer(int width, int height) : width_(width), height_(height) {
  imgui_.reset(ImGui::CreateContext());
  ImGui::SetCurrentContext(imgui_.get());
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // headless: no imgui.ini next to the frames
  io.DisplaySize = {static_cast<float>(width), static_cast<float>(height)};
  io.MousePos = {-1.0f, -1.0f};  // no hover tooltips in rendered frames
  ui::apply_style();
  context_ = std::make_unique<OffscreenContext>(width, height);
  gl_ = std::make_unique<GlRenderer>(OffscreenContext::proc_loader());
}

HeadlessRenderer::~HeadlessRenderer() {
  ImGui::SetCurrentContext(imgui_.get());
  gl_.reset();
  context_.reset();
}

cv::Mat HeadlessRenderer::render(const ui::FrameInput& in, ui::UiState& ui) {
  ImGui::SetCurrentContext(imgui_.get());
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = {static_cast<float>(width_), static_cast<float>(height_)};
  io.DeltaTime = 1.0f / 30.0f;
  // ImGui sizes tables and text-fitted items from the previous frame: one unseen frame first
  // makes the first image match every later one.
  for (int pass = warm_ ? 1 : 0; pass < 2; ++pass) {
    gl_->new_frame();
    ImGui::NewFrame();
    ui::draw_frame(in, ui, static_cast<float>(width_), static_cast<float>(height_));
    gl_->render(width_, height_);
  }
  warm_ = true;
  return gl_->read_pixels(width_, height_);
}

}  // namespace toponav::app
