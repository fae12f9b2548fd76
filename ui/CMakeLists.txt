# ui/: presentation. Every panel is a function of a StepRecord (plus the building for maps) and a
# small UiState, drawn with Dear ImGui; GL never appears here (textures arrive as ImTextureID from
# the backend in app/), so the same panels serve the window and the OSMesa renderer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

add_library(toponav_ui
  palette.cpp
  top_down_map.cpp
  trace_map.cpp
  result_plots.cpp
  frame_layout.cpp
  draw_util.cpp
  header_panel.cpp
  panorama_panel.cpp
  action_scores_panel.cpp
  perception_panel.cpp
  scene_graph_panel.cpp
  map_panel.cpp
  timeline_panel.cpp
  episode_browser_panel.cpp
  config_panel.cpp
  debugger_frame.cpp
  perception_plots.cpp
)
add_library(toponav::ui ALIAS toponav_ui)
target_include_directories(toponav_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(toponav_ui PUBLIC toponav::engine toponav::sim ${OpenCV_LIBS} PkgConfig::IMGUI)
target_include_directories(toponav_ui SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
toponav_warnings(toponav_ui)
