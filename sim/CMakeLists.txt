add_library(toponav_sim
  region_codes.cpp
  building.cpp
  building_io.cpp
  ray_scene.cpp
  layout.cpp
  layout_generator.cpp
  furniture.cpp
  geometry_builder.cpp
  navigability.cpp
  room_graph.cpp
  layout_stats.cpp
  mp3d_import.cpp
  mesh_import.cpp
  mesh_regions.cpp
  mesh_load.cpp
  mesh_viewpoints.cpp
  mesh_bridge.cpp
  mesh_export.cpp
  panorama_renderer.cpp
  object_visibility.cpp
  simulator.cpp
)
add_library(toponav::sim ALIAS toponav_sim)
target_include_directories(toponav_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(toponav_sim
  PUBLIC Eigen3::Eigen
  PRIVATE embree assimp::assimp nlohmann_json::nlohmann_json Threads::Threads)
toponav_warnings(toponav_sim)
