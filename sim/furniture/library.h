#pragma once
/// @file
/// @brief The furniture the generator places: the furniture table plus the cached catalogue models
/// its classes name, and the texture store their materials' keys resolve in.
///
/// Nothing here looks at the environment or keeps process-wide state: the app fills a
/// FurnitureConfig once (app/resources.h reads TOPONAV_FURNITURE_CATALOGUE, TOPONAV_FURNITURE_CACHE,
/// XDG_CACHE_HOME, HOME and TOPONAV_RESOURCES), builds one FurnitureLibrary from it and passes it to
/// generate_building. The buildings of (split, seed, k) are then a function of that library alone.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/furniture/model.h"
#include "sim/furniture/table.h"

namespace toponav::sim {

class TextureStore;

/// @brief Debian's sweethome3d-furniture catalogue folder, the usual FurnitureConfig::catalogue.
inline constexpr const char* kDebianFurnitureCatalogue = "/usr/share/sweethome3d/furniture";

/// @brief Where a FurnitureLibrary comes from (filled by the executable, see the file comment).
struct FurnitureConfig {
  std::filesystem::path catalogue;  //!< folder of Sweet Home 3D .sh3f catalogues
  std::filesystem::path cache;      //!< furniture cache root (layout: cache.h); also the textures' root
  std::filesystem::path table;      //!< furniture table file (resources/furniture_classes.json)
};

/// @brief A furniture table with the models available for it. Immutable once built.
class FurnitureLibrary {
 public:
  /// @brief Boxes only: no class has a model.
  explicit FurnitureLibrary(FurnitureTable table = {});
  /// @brief A table and models (ids not in the table are kept but never drawn); `textures` resolves
  /// the models' texture keys (nullptr: drawn without image textures).
  FurnitureLibrary(FurnitureTable table, std::vector<FurnitureModel> models,
                   std::shared_ptr<TextureStore> textures = nullptr);

  /// @brief The table's models from the cache under `cache_root` for the catalogues in
  /// `catalogue_dir`, building the cache first when it does not exist (one line on stderr).
  /// @throws Error when the catalogue folder holds no .sh3f or the cache cannot be written
  static FurnitureLibrary from_cache(FurnitureTable table, const std::filesystem::path& catalogue_dir,
                                     const std::filesystem::path& cache_root);

  /// @brief The library of `config`: its table, with the table's models from the cache (built
  /// first when absent) and a texture store for the cache's textures.
  /// @throws Error naming the catalogue folder and the package sweethome3d-furniture when the folder
  /// holds no .sh3f (a box-furnished building would silently differ under the same id), or when
  /// the table or the cache cannot be read
  static FurnitureLibrary load(const FurnitureConfig& config);

  const FurnitureTable& table() const { return table_; }
  /// @brief A model by catalogue id, or nullptr.
  const FurnitureModel* find(const std::string& id) const;
  /// @brief The class's variants (or its fallback variants) whose every model is available, in
  /// the table's order.
  std::vector<const std::vector<std::string>*> available_variants(const std::string& cls, bool fallback = false) const;
  size_t num_models() const { return models_.size(); }
  /// @brief Where the models' texture keys resolve (set on every mesh built from this library);
  /// nullptr for a boxes-only library.
  const std::shared_ptr<TextureStore>& textures() const { return textures_; }

 private:
  FurnitureTable table_;
  std::map<std::string, FurnitureModel> models_;
  std::shared_ptr<TextureStore> textures_;
};

}  // namespace toponav::sim
