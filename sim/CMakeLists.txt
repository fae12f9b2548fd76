find_package(meshoptimizer REQUIRED)  # meshoptimizer::meshoptimizer
# Debian's libzip CMake config names tools of another package (zipcmp); pkg-config does not.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)  # PkgConfig::LIBZIP

add_library(toponav_sim
  region_codes.cpp
  building.cpp
  building_io.cpp
  json_file.cpp
  mesh_glb.cpp
  ray_scene.cpp
  layout.cpp
  layout_generator.cpp
  furniture.cpp
  furniture_table.cpp
  furniture_catalogue.cpp
  furniture_model.cpp
  furniture_cache.cpp
  furniture_library.cpp
  sh3f_model.cpp
  mesh_simplify.cpp
  zip_archive.cpp
  texture_store.cpp
  geometry_builder.cpp
  navigability.cpp
  room_graph.cpp
  layout_stats.cpp
  mp3d_import.cpp
  mp3d_format.cpp
  mesh_import.cpp mesh_regions.cpp mesh_load.cpp mesh_viewpoints.cpp mesh_bridge.cpp mesh_export.cpp
  panorama_renderer.cpp materials.cpp sky.cpp room_lights.cpp panorama_cache.cpp colour_baseline.cpp
  object_visibility.cpp
  simulator.cpp
)
add_library(toponav::sim ALIAS toponav_sim)
target_include_directories(toponav_sim PUBLIC ${PROJECT_SOURCE_DIR})
# The furniture table is a resource (resources/furniture_classes.json), found as the app finds it.
target_compile_definitions(toponav_sim PRIVATE TOPONAV_RESOURCE_DIR="${TOPONAV_RESOURCE_DIR}")
target_link_libraries(toponav_sim
  PUBLIC Eigen3::Eigen
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE embree assimp::assimp Threads::Threads
          meshoptimizer::meshoptimizer PkgConfig::LIBZIP ${OpenCV_LIBS})
toponav_warnings(toponav_sim)
