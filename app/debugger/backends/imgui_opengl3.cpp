// Dear ImGui's OpenGL3 renderer backend, compiled from the source Debian ships with libimgui-dev
// (the copy inside libimgui.a opens libGL/GLX itself and fails under OSMesa, STACK.md). Here it is
// built with IMGUI_IMPL_OPENGL_LOADER_CUSTOM on top of ImGui's bundled gl3w loader, whose
// implementation this file also holds; callers run imgl3wInit2(OSMesaGetProcAddress) or
// imgl3wInit2(glfwGetProcAddress) for their context, so one binary serves the window and the
// headless path without linking libGL. The include path is set in app/CMakeLists.txt.
#define IMGL3W_IMPL
#include "imgui_impl_opengl3_loader.h"
#define IMGUI_IMPL_OPENGL_LOADER_CUSTOM
#include "imgui_impl_opengl3.cpp"  // NOLINT(bugprone-suspicious-include): the Debian backend source
