# ui/: presentation (colours, layout). The ImGui panels arrive with the debugger issue; for now the
# top-down map image drawn with OpenCV.
add_library(toponav_ui
  palette.cpp
  top_down_map.cpp
)
add_library(toponav::ui ALIAS toponav_ui)
target_include_directories(toponav_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(toponav_ui PUBLIC toponav::engine toponav::sim ${OpenCV_LIBS})
target_include_directories(toponav_ui SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
toponav_warnings(toponav_ui)
