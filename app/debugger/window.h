#pragma once
/// @file
/// @brief The debugger in a GLFW window: draws a GuiSession's traces with the panels `render`
/// draws (ui/debugger_frame.h) and hands the user's intents back to it. GLFW and GL stay in
/// window.cpp.
#include <string>

#include "app/debugger/gui_session.h"

namespace toponav::app {

struct WindowOptions {
  std::string screenshot;  //!< debug/tests: write the frame here after `frames` frames, then close
  int frames = 3;
};

/// @brief Opens a 1280×720 window and runs until it is closed (or the screenshot is written).
/// Returns 0, or 1 with a one-line message when there is no display or no GL 3.3 context.
int run_window(GuiSession& session, const WindowOptions& options);

}  // namespace toponav::app
