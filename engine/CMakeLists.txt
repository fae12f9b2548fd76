add_library(toponav_engine
  geodesic.cpp
  episode.cpp
  instruction.cpp
  episode_generator.cpp
  metrics.cpp
  results_io.cpp
  results_csv.cpp
  agent_spec.cpp
  scene_graph.cpp
  scene_graph_export.cpp
  ground_truth.cpp
  perception.cpp
  type_markov.cpp
  prediction.cpp
  predictor_data.cpp
  predictor_training.cpp
  predictor_eval.cpp
  learned_prediction.cpp
  hindsight.cpp
  navigator.cpp
  agent.cpp
  trace.cpp
  evaluation.cpp
  eval_run.cpp
  result_spill.cpp
  outcome_diff.cpp
  room_classifier_input.cpp
  learned_perception.cpp
  same_room_data.cpp
  mapping_metrics.cpp
  mapping_check.cpp
  step_marks.cpp
  room_classifier_data.cpp
  same_room_eval.cpp
  view_features.cpp
  view_data.cpp
  navigator_features.cpp
  room_navigation.cpp
  learned_navigator.cpp
  navigator_training.cpp
)
add_library(toponav::engine ALIAS toponav_engine)
target_include_directories(toponav_engine PUBLIC ${PROJECT_SOURCE_DIR})
find_package(ZLIB REQUIRED)  # the panorama-set cache's CRC-32
target_link_libraries(toponav_engine
  PUBLIC toponav::sim toponav::models
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads ZLIB::ZLIB)
toponav_warnings(toponav_engine)
