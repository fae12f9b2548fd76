#pragma once
/// @file
/// @brief What toponav takes from the environment, read here and nowhere else: where resources/
/// and the furniture are. Commands call these once and pass the results down; the libraries
/// (sim, engine) never read the environment (STYLE.md: a process owns its resources).
#include <filesystem>
#include <memory>

#include "sim/furniture/library.h"

namespace toponav::sim {
class TextureStore;
}

namespace toponav::app {

/// @brief The resources folder (env TOPONAV_RESOURCES overrides the compile-time path).
std::filesystem::path resources_dir();

/// @brief Where the furniture comes from: catalogue TOPONAV_FURNITURE_CATALOGUE, else Debian's
/// (sim::kDebianFurnitureCatalogue); cache TOPONAV_FURNITURE_CACHE, else
/// $XDG_CACHE_HOME/toponav/furniture, else ~/.cache/toponav/furniture (per user, outside every
/// buildings root, shared by all of them); table resources_dir()/furniture_classes.json.
sim::FurnitureConfig furniture_config();

/// @brief The library of furniture_config(): what `gen` furnishes with.
/// @throws sim::Error in one line naming the catalogue folder and sweethome3d-furniture when the
/// catalogue is missing
std::shared_ptr<const sim::FurnitureLibrary> load_furniture_library();

/// @brief A texture store for the buildings a command loads (furniture_config().cache), to pass
/// to sim::load_building.
std::shared_ptr<sim::TextureStore> furniture_textures();

}  // namespace toponav::app
