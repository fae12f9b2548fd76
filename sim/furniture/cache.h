#pragma once
/// @file
/// @brief The furniture model cache: catalogue models decimated and normalised once, shared by
/// every building.
///
/// Layout of a cache root (the app's default: ~/.cache/toponav/furniture, see app/resources.h):
///
///     <root>/textures/<16 hex>.png   texture images, ≤ max_texture_px a side, named by content
///                                    (key "furniture/<16 hex>.png"; any cache version shares them)
///     <root>/<key>/index.json        the models: id, name, category, catalogue, creator, license,
///                                    size (m), file, triangles before and after decimation
///     <root>/<key>/<16 hex>.bin      one FurnitureModel per file (format: furniture_model.h)
///
/// `<key>` hashes what the cache is made of (format version, decimation and texture limits, the
/// model ids asked for, and each catalogue file's name, size and properties), so another
/// catalogue or table gets its own folder and a stale one is never read. Building is
/// deterministic: the same inputs give the same bytes (no times, no paths in any file).
/// A folder appears only complete (built beside it, then renamed), so concurrent builds are safe.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sim/furniture/model.h"

namespace toponav::sim {

/// @brief What to build the cache from and where.
struct FurnitureCacheConfig {
  std::filesystem::path catalogue_dir;  //!< folder of .sh3f files
  std::filesystem::path root;           //!< cache root
  std::vector<std::string> model_ids;   //!< catalogue ids to cache (from the furniture table)
  size_t max_triangles = 2000;          //!< per model after decimation
  int max_texture_px = 256;             //!< textures are downscaled to fit this square
};

/// @brief Metadata of a cached model (index.json); the geometry is in `file`.
struct CachedModelInfo {
  std::string id, name, category, catalogue, creator, license;
  double width = 0, depth = 0, height = 0, elevation = 0;  //!< m
  std::string file;               //!< file name inside the key folder
  size_t source_triangles = 0;    //!< in the catalogue's OBJ
  size_t triangles = 0;           //!< after decimation
};

/// @brief Summary of a cache (its index).
struct FurnitureCacheIndex {
  std::filesystem::path dir;               //!< <root>/<key>
  std::vector<CachedModelInfo> models;     //!< sorted by id
  std::vector<std::string> missing;        //!< ids asked for but found in no catalogue
};

/// @brief <root>/<key> for a config (reads each catalogue's properties to hash them).
/// @throws Error when the catalogue folder holds no .sh3f file
std::filesystem::path furniture_cache_dir(const FurnitureCacheConfig& cfg);

/// @brief Builds the cache folder of `cfg` (replacing an existing one) and returns its index.
/// Catalogues are searched in file-name order; an id found in none is listed as missing.
/// @param progress called after each model with (done, total)
/// @throws Error naming the file on unreadable catalogues or models, or an unwritable root
FurnitureCacheIndex build_furniture_cache(const FurnitureCacheConfig& cfg,
                                          const std::function<void(int, int)>& progress = {});

/// @brief Reads <dir>/index.json. @throws Error when missing or malformed
FurnitureCacheIndex read_furniture_cache_index(const std::filesystem::path& dir);

/// @brief Loads one cached model (id and sizes from `info`). @throws Error when malformed
FurnitureModel load_cached_model(const FurnitureCacheIndex& index, const CachedModelInfo& info);

/// @brief The file of a texture key ("furniture/<name>" → <root>/textures/<name>).
std::filesystem::path furniture_texture_file(const std::filesystem::path& root, const std::string& key);

}  // namespace toponav::sim
