// toponav gui: the debugger in a GLFW window. Replay (--trace), a results browser (--results)
// or live mode (--buildings + --episodes: an agent stepped by hand, overrides as branches, shown
// side by side with the branch they forked from). The panels are the ones `render` draws.
#include <cstdio>
#include <cstdlib>

#include "app/commands.h"
#include "app/debugger/gui_session.h"
#include "app/debugger/window.h"
#include "app/resources.h"
#include "core/output_path.h"
#include "engine/trace.h"
#include "sim/error.h"

namespace toponav::app {

int cmd_gui(const GuiArgs& a) {
  const int modes = !a.trace.empty() + !a.results.empty() + (!a.buildings.empty() || !a.episodes.empty());
  if (modes != 1) throw sim::Error("gui", "give one of --trace FILE, --results DIR, or --buildings DIR --episodes FILE");
  if (a.results.size() > 2) throw sim::Error("gui", "--results takes one directory, or two to compare (A and B)");
  if (a.trace.empty() && a.results.empty() && (a.buildings.empty() || a.episodes.empty()))
    throw sim::Error("gui", "live mode needs both --buildings DIR and --episodes FILE");
  const char* display = std::getenv("DISPLAY");
  if ((!display || !*display) && !std::getenv("WAYLAND_DISPLAY")) {
    std::fprintf(stderr, "toponav: gui: no display (DISPLAY is not set); use `toponav render --trace FILE --out DIR` for headless frames\n");
    return 1;
  }
  // Data first: a bad input fails before a window opens.
  if (!a.screenshot.empty()) toponav::check_output_file(a.screenshot, toponav::OutputKind::kPng);
  const auto textures = furniture_textures();
  GuiSession session = !a.results.empty() ? GuiSession::results(a.results, a.buildings, textures)
                       : !a.trace.empty() ? [&] {
                           engine::Trace t = engine::load_trace(a.trace);
                           if (t.steps.empty()) throw sim::Error(a.trace, "trace has no steps");
                           return GuiSession::replay(std::move(t), a.buildings, textures);
                         }()
                                          : GuiSession::live(a.buildings, a.episodes, textures);
  WindowOptions o;
  o.screenshot = a.screenshot;
  o.frames = a.frames;
  return run_window(session, o);
}

}  // namespace toponav::app
