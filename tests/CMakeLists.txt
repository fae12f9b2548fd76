find_package(GTest REQUIRED)
include(GoogleTest)

# Every test furnishes from the tiny fixture catalogue (tests/resources/furniture, made by
# scripts/make-furniture-fixture.py) into a cache in the build tree: no test needs the 120 MB
# sweethome3d-furniture package, and none touches the user's cache. Library-level tests pass these
# paths explicitly (tests/sim/furniture_fixture.h); the CLI tests get them through the environment,
# which only the app reads.
set(TOPONAV_TEST_FURNITURE_CATALOGUE "${CMAKE_CURRENT_SOURCE_DIR}/resources/furniture")
set(TOPONAV_TEST_FURNITURE_CACHE "${CMAKE_CURRENT_BINARY_DIR}/furniture_cache")

add_executable(toponav_tests
  core/test_atomic_file.cpp
  core/test_output_path.cpp
  sim/test_building_io.cpp
  sim/procgen/test_generator.cpp
  sim/test_navigability.cpp
  sim/test_room_graph.cpp
  sim/import/test_mp3d_import.cpp
  sim/import/test_mesh_import.cpp
  sim/import/test_mesh_import_stairs.cpp
  sim/render/test_panorama_renderer.cpp
  sim/render/test_render_golden.cpp sim/render/test_room_lights.cpp sim/render/test_materials.cpp sim/render/test_panorama_cache.cpp
  sim/render/test_colour_baseline.cpp
  sim/test_simulator.cpp
  sim/furniture/test_furniture.cpp
  engine/test_episodes.cpp
  engine/test_instruction.cpp
  engine/test_metrics.cpp
  engine/test_agent.cpp
  engine/test_trace.cpp
  engine/test_eval.cpp
  engine/test_result_spill.cpp
  engine/test_results_csv.cpp
  engine/test_step_marks.cpp
  engine/test_outcome_diff.cpp
  engine/test_learned_perception.cpp
  engine/test_mapping_metrics.cpp
  engine/test_observation_boundary.cpp
  app/test_localizer_cli.cpp
  ui/test_palette.cpp
  ui/test_top_down_map.cpp
  ui/test_panels.cpp
  app/debugger/test_render_cli.cpp
  app/debugger/test_export_cli.cpp
  app/test_cli.cpp
  app/test_progress.cpp
  app/test_perception_cli.cpp
  app/test_predictor_cli.cpp
  app/test_experiment_cli.cpp
  app/test_navigator_cli.cpp
  engine/test_same_room_eval.cpp
  models/test_gradients.cpp
  models/test_training.cpp
  models/test_weights_io.cpp
  models/test_batch_norm.cpp
  models/test_same_room.cpp
  models/test_room_classifier.cpp
  models/test_allocator.cpp
  models/test_parallel.cpp
  models/test_cggn.cpp
  models/test_view_net.cpp
  engine/test_predictor.cpp
  engine/test_room_navigation.cpp
  models/test_navigator_net.cpp
  app/test_reliability.cpp
  app/reliability/fixture.cpp
  app/reliability/rows_buildings.cpp
  app/reliability/rows_runs.cpp
  app/reliability/rows_flags.cpp
)
target_include_directories(toponav_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(toponav_tests PRIVATE
  TOPONAV_BINARY="$<TARGET_FILE:toponav>"
  TOPONAV_TEST_RESOURCES="${CMAKE_CURRENT_SOURCE_DIR}/resources"
  TOPONAV_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/test_output"
  TOPONAV_TEST_FURNITURE_CATALOGUE="${TOPONAV_TEST_FURNITURE_CATALOGUE}"
  TOPONAV_TEST_FURNITURE_CACHE="${TOPONAV_TEST_FURNITURE_CACHE}"
  TOPONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(toponav_tests PRIVATE toponav_app_commands
  toponav::sim toponav::models toponav::engine toponav::ui
  nlohmann_json::nlohmann_json GTest::gtest_main Threads::Threads)
add_dependencies(toponav_tests toponav)
toponav_warnings(toponav_tests)
set(TOPONAV_TEST_FURNITURE_ENV
  "TOPONAV_FURNITURE_CATALOGUE=${TOPONAV_TEST_FURNITURE_CATALOGUE}"
  "TOPONAV_FURNITURE_CACHE=${TOPONAV_TEST_FURNITURE_CACHE}")
gtest_discover_tests(toponav_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "${TOPONAV_TEST_FURNITURE_ENV}")
