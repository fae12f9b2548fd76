# app/debugger/: the debugger runtime — GL renderer of the ui panels, OSMesa offscreen context,
# GLFW window sessions (live agent, recorded results), frames and MP4 video of a trace. The only
# target that links GL, GLFW and OSMesa, all PRIVATE: its headers name none of them.
# ImGui's OpenGL3 backend is compiled from Debian's source with a custom loader
# (backends/imgui_opengl3.cpp): GL entry points come from OSMesaGetProcAddress or
# glfwGetProcAddress, so nothing links libGL; the GLFW platform backend comes from libimgui.a.
set(TOPONAV_IMGUI_BACKEND_SRC /usr/share/doc/libimgui-dev/examples/backends)
if(NOT EXISTS ${TOPONAV_IMGUI_BACKEND_SRC}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "${TOPONAV_IMGUI_BACKEND_SRC}/imgui_impl_opengl3.cpp not found: install libimgui-dev (scripts/install-deps.sh)")
endif()
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)

add_library(toponav_debugger STATIC
  gl_renderer.cpp
  offscreen_context.cpp
  headless_renderer.cpp
  step_images.cpp
  trace_frames.cpp
  episode_video.cpp
  h264_encoder.cpp
  results_session.cpp
  live_session.cpp
  gui_session.cpp
  window.cpp
  backends/imgui_opengl3.cpp
)
add_library(toponav::debugger ALIAS toponav_debugger)
target_include_directories(toponav_debugger PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(toponav_debugger PRIVATE /usr/include/imgui/backends)
set_source_files_properties(backends/imgui_opengl3.cpp PROPERTIES
  INCLUDE_DIRECTORIES ${TOPONAV_IMGUI_BACKEND_SRC} COMPILE_OPTIONS "-w;-fno-sanitize=bounds")
# -fno-sanitize=bounds (a no-op without sanitizers): Debian imgui 1.86's imgui_impl_opengl3_loader.h
# lists 54 procedure names for its ptr[53] array; the write stays inside the union, but UBSan reports
# the index on every GL context. Only this one Debian header is exempt; docs/reliability.md says so.
target_link_libraries(toponav_debugger
  PUBLIC toponav_resources toponav::ui toponav::engine toponav::sim ${OpenCV_LIBS}
  PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG glfw Threads::Threads)
toponav_warnings(toponav_debugger)
