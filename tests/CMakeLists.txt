find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(toponav_tests
  sim/test_building_io.cpp
  sim/test_generator.cpp
  sim/test_navigability.cpp
  sim/test_room_graph.cpp
  sim/test_mp3d_import.cpp
  sim/test_mesh_import.cpp
  sim/test_panorama_renderer.cpp
  sim/test_simulator.cpp
  engine/test_episodes.cpp
  engine/test_instruction.cpp
  engine/test_metrics.cpp
  engine/test_agent.cpp
  engine/test_trace.cpp
  engine/test_eval.cpp
  engine/test_outcome_diff.cpp
  ui/test_palette.cpp
  ui/test_top_down_map.cpp
  ui/test_panels.cpp
  ui/test_render_cli.cpp
  app/test_cli.cpp
)
target_include_directories(toponav_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(toponav_tests PRIVATE
  TOPONAV_BINARY="$<TARGET_FILE:toponav>"
  TOPONAV_TEST_RESOURCES="${CMAKE_CURRENT_SOURCE_DIR}/resources"
  TOPONAV_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/test_output")
target_link_libraries(toponav_tests PRIVATE toponav_app_commands toponav::sim toponav::engine toponav::ui
  nlohmann_json::nlohmann_json GTest::gtest_main Threads::Threads)
add_dependencies(toponav_tests toponav)
toponav_warnings(toponav_tests)
gtest_discover_tests(toponav_tests DISCOVERY_TIMEOUT 60)
