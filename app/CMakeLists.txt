add_library(toponav_app_commands STATIC
  resources.cpp
  learned_models.cpp
  cmd_gen.cpp
  cmd_info.cpp
  cmd_import_mp3d.cpp
  cmd_import_mesh.cpp
  cmd_furniture_cache.cpp
  cmd_stats.cpp
  cmd_eval_colour.cpp
  cmd_pano.cpp
  cmd_map.cpp
  cmd_demo.cpp
  cmd_bench.cpp
  cmd_episodes.cpp
  cmd_diff.cpp
  cmd_eval.cpp
  cmd_train.cpp
  cmd_localizer.cpp
  same_room_eval.cpp
  cmd_eval_mapping.cpp
  cmd_train_perception.cpp
  cmd_eval_perception.cpp
  perception_plots.cpp
  cmd_render.cpp
  cmd_gui.cpp
  gl_renderer.cpp
  offscreen_context.cpp
  headless_renderer.cpp
  step_images.cpp
  trace_frames.cpp
  episode_video.cpp
  results_session.cpp
  live_session.cpp
  backends/imgui_opengl3.cpp
)
target_include_directories(toponav_app_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(toponav_app_commands PRIVATE TOPONAV_RESOURCE_DIR="${TOPONAV_RESOURCE_DIR}")
target_link_libraries(toponav_app_commands PUBLIC toponav::ui toponav::engine toponav::sim nlohmann_json::nlohmann_json benchmark::benchmark
  ${OpenCV_LIBS} Threads::Threads)
toponav_warnings(toponav_app_commands)
# The debugger's GL side: ImGui's OpenGL3 backend compiled from Debian's source with a custom
# loader (backends/imgui_opengl3.cpp), GL entry points from OSMesaGetProcAddress or
# glfwGetProcAddress, so nothing links libGL; the GLFW platform backend comes from libimgui.a.
set(TOPONAV_IMGUI_BACKEND_SRC /usr/share/doc/libimgui-dev/examples/backends)
if(NOT EXISTS ${TOPONAV_IMGUI_BACKEND_SRC}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "${TOPONAV_IMGUI_BACKEND_SRC}/imgui_impl_opengl3.cpp not found: install libimgui-dev (scripts/install-deps.sh)")
endif()
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
target_include_directories(toponav_app_commands PRIVATE /usr/include/imgui/backends)
set_source_files_properties(backends/imgui_opengl3.cpp PROPERTIES
  INCLUDE_DIRECTORIES ${TOPONAV_IMGUI_BACKEND_SRC} COMPILE_OPTIONS "-w")
target_link_libraries(toponav_app_commands PUBLIC PkgConfig::OSMESA glfw)

add_executable(toponav main.cpp)
target_link_libraries(toponav PRIVATE toponav_app_commands CLI11::CLI11)
toponav_warnings(toponav)
