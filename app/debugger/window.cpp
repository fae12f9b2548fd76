#include "app/debugger/window.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "app/debugger/gl_renderer.h"
#include "app/debugger/step_images.h"
#include "imgui_impl_glfw.h"
#include "ui/debugger_frame.h"
#include "ui/image_output.h"
#include "ui/timeline_panel.h"

namespace toponav::app {
namespace {

constexpr int kWidth = 1280, kHeight = 720;

struct GlfwWindowDeleter {
  void operator()(GLFWwindow* w) const {
    glfwDestroyWindow(w);
    glfwTerminate();
  }
};
struct ImGuiContextDeleter {
  void operator()(ImGuiContext* c) const { ImGui::DestroyContext(c); }
};

/// The images of the traces a frame shows, rebuilt when the session shows other traces.
struct ShownImages {
  std::string key;
  std::unique_ptr<StepImages> images[2];
};

/// One frame: bind the session's traces, draw the panels, and hand the intents back.
void draw_one_frame(GuiSession& session, GlRenderer& gl, ShownImages& cache, ui::UiState& ui, int w, int h,
                    bool screenshot) {
  const ShownTraces shown = session.shown();
  if (shown.key != cache.key) {
    for (auto& im : cache.images) im.reset();
    for (int i = 0; i < shown.count; ++i)
      cache.images[i] = std::make_unique<StepImages>(gl, shown.building, shown.traces[i]->pano_width,
                                                     shown.traces[i]->pano_height);
    cache.key = shown.key;
  }
  ImGui_ImplGlfw_NewFrame();
  if (screenshot) ImGui::GetIO().MousePos = {-FLT_MAX, -FLT_MAX};  // no hover in screenshots
  gl.new_frame();
  ImGui::NewFrame();
  int longest = 0;
  for (int i = 0; i < shown.count; ++i) longest = std::max(longest, static_cast<int>(shown.traces[i]->steps.size()));
  ui::advance_playback(ui, longest, ImGui::GetIO().DeltaTime);
  ui::EpisodeView views[2];
  ui::FrameInput in;
  in.view_count = shown.count;
  in.list = session.list();
  in.sidebar = session.is_live() || session.list() != nullptr;
  for (int i = 0; i < shown.count; ++i) {
    views[i].trace = shown.traces[i];
    views[i].step = std::clamp(ui.step, 0, static_cast<int>(shown.traces[i]->steps.size()) - 1);
    views[i].outcome = shown.outcomes[i];
    views[i].label = shown.labels[i];
    cache.images[i]->fill(views[i], ui.overlay);
    in.views[i] = &views[i];
  }
  ui::draw_frame(in, ui, static_cast<float>(w), static_cast<float>(h));
  gl.render(w, h);
}

}  // namespace

int run_window(GuiSession& session, const WindowOptions& options) {
  const char* display = std::getenv("DISPLAY");
  if (!glfwInit()) {
    std::fprintf(stderr, "toponav: gui: cannot open the display %s; use `toponav render` for headless frames\n",
                 display ? display : "");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  std::unique_ptr<GLFWwindow, GlfwWindowDeleter> window(glfwCreateWindow(kWidth, kHeight, "toponav", nullptr, nullptr));
  if (!window) {
    glfwTerminate();
    std::fprintf(stderr, "toponav: gui: cannot create a GL 3.3 window; use `toponav render` for headless frames\n");
    return 1;
  }
  glfwMakeContextCurrent(window.get());
  const bool screenshot = !options.screenshot.empty();
  glfwSwapInterval(screenshot ? 0 : 1);
  std::unique_ptr<ImGuiContext, ImGuiContextDeleter> imgui(ImGui::CreateContext());
  ImGui::GetIO().IniFilename = nullptr;  // fixed layout: nothing worth saving
  ui::apply_style();
  ImGui_ImplGlfw_InitForOpenGL(window.get(), true);
  {
    GlRenderer gl([](const char* n) -> GlProc { return glfwGetProcAddress(n); });
    ShownImages cache;
    ui::UiState ui;
    ui.live = session.is_live();
    for (int frame = 1; !glfwWindowShouldClose(window.get()); ++frame) {
      glfwPollEvents();
      int w = kWidth, h = kHeight;
      glfwGetFramebufferSize(window.get(), &w, &h);
      draw_one_frame(session, gl, cache, ui, w, h, screenshot);
      if (screenshot && frame >= options.frames) {
        ui::write_png_atomically(gl.read_pixels(w, h), options.screenshot);
        break;
      }
      glfwSwapBuffers(window.get());
      session.carry_out(ui);
    }
    for (auto& im : cache.images) im.reset();
  }
  ImGui_ImplGlfw_Shutdown();
  return 0;
}

}  // namespace toponav::app
