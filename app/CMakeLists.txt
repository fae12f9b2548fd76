# app/: the one executable `toponav`. main.cpp parses flags (CLI11 lives only there) and calls one
# function per subcommand (cmd_<name>.cpp); the debugger runtime and the benchmarks are their own
# targets below it.
# Where resources/ is (the one place the environment is read) and the shipped modules a spec needs.
add_library(toponav_resources STATIC resources.cpp learned_models.cpp)
target_include_directories(toponav_resources PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(toponav_resources PRIVATE TOPONAV_RESOURCE_DIR="${TOPONAV_RESOURCE_DIR}")
target_link_libraries(toponav_resources PUBLIC toponav::engine)
toponav_warnings(toponav_resources)

add_subdirectory(debugger)
if(TOPONAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

add_library(toponav_app_commands STATIC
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
  cmd_episodes.cpp
  cmd_diff.cpp
  cmd_eval.cpp
  cmd_train.cpp
  cmd_predictor.cpp
  cmd_localizer.cpp
  cmd_view.cpp
  cmd_parse.cpp
  cmd_experiment.cpp
  cmd_area_goal_rooms.cpp
  cmd_navigator.cpp
  cmd_eval_mapping.cpp
  cmd_train_perception.cpp
  cmd_eval_perception.cpp
  cmd_render.cpp
  cmd_export.cpp
  cmd_plot.cpp
  progress.cpp
  cmd_gui.cpp
)
target_include_directories(toponav_app_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(toponav_app_commands PRIVATE TOPONAV_RESOURCE_DIR="${TOPONAV_RESOURCE_DIR}")
target_link_libraries(toponav_app_commands PUBLIC toponav_resources toponav::debugger toponav::ui toponav::engine toponav::sim
  nlohmann_json::nlohmann_json ${OpenCV_LIBS} Threads::Threads)
toponav_warnings(toponav_app_commands)

add_executable(toponav main.cpp)
target_link_libraries(toponav PRIVATE toponav_app_commands CLI11::CLI11)
if(TOPONAV_BUILD_BENCHMARKS)
  target_link_libraries(toponav PRIVATE toponav_bench)
  target_compile_definitions(toponav PRIVATE TOPONAV_HAVE_BENCH=1)
endif()
toponav_warnings(toponav)
