add_library(toponav_app_commands STATIC
  resources.cpp
  cmd_gen.cpp
  cmd_info.cpp
  cmd_import_mp3d.cpp
  cmd_import_mesh.cpp
  cmd_stats.cpp
  cmd_pano.cpp
  cmd_map.cpp
  cmd_demo.cpp
  cmd_bench.cpp
  cmd_episodes.cpp
  cmd_diff.cpp
  cmd_eval.cpp
  cmd_train.cpp
  cmd_render.cpp
)
target_include_directories(toponav_app_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(toponav_app_commands PRIVATE TOPONAV_RESOURCE_DIR="${TOPONAV_RESOURCE_DIR}")
target_link_libraries(toponav_app_commands PUBLIC toponav::ui toponav::engine toponav::sim nlohmann_json::nlohmann_json benchmark::benchmark
  ${OpenCV_LIBS} Threads::Threads)
toponav_warnings(toponav_app_commands)

add_executable(toponav main.cpp)
target_link_libraries(toponav PRIVATE toponav_app_commands CLI11::CLI11)
toponav_warnings(toponav)
