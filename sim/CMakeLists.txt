find_package(meshoptimizer REQUIRED)  # meshoptimizer::meshoptimizer
# Debian's libzip CMake config names tools of another package (zipcmp); pkg-config does not.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)  # PkgConfig::LIBZIP

add_library(toponav_sim
  # the building, its files and the simulator
  region_codes.cpp
  building.cpp
  building_io.cpp
  json_file.cpp
  mesh_glb.cpp
  ray_scene.cpp
  navigability.cpp
  room_graph.cpp
  room_graph_stats.cpp
  object_visibility.cpp
  simulator.cpp
  # procgen/: the procedural generator (plan, geometry)
  procgen/layout.cpp
  procgen/generator.cpp
  procgen/geometry_builder.cpp
  # furniture/: Sweet Home 3D catalogue, decimated model cache, placement
  furniture/placement.cpp
  furniture/table.cpp
  furniture/catalogue.cpp
  furniture/model.cpp
  furniture/cache.cpp
  furniture/library.cpp
  furniture/sh3f_model.cpp
  furniture/simplify.cpp
  furniture/zip_archive.cpp
  # import/: real MP3D metadata and a user's own meshes
  import/mp3d_import.cpp
  import/mp3d_format.cpp
  import/mesh_import.cpp
  import/mesh_regions.cpp
  import/mesh_load.cpp
  import/mesh_viewpoints.cpp
  import/mesh_bridge.cpp
  import/mesh_export.cpp
  # render/: the Embree panorama renderer and its appearance
  render/panorama_renderer.cpp
  render/materials.cpp
  render/sky.cpp
  render/room_lights.cpp
  render/texture_store.cpp
  render/panorama_cache.cpp
  render/colour_baseline.cpp
)
add_library(toponav::sim ALIAS toponav_sim)
target_include_directories(toponav_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(toponav_sim
  PUBLIC toponav::core Eigen3::Eigen
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE embree assimp::assimp Threads::Threads
          meshoptimizer::meshoptimizer PkgConfig::LIBZIP ${OpenCV_LIBS})
toponav_warnings(toponav_sim)
