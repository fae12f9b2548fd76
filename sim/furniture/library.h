#pragma once
/// @file
/// @brief The furniture the generator places: the furniture table plus the cached catalogue models
/// its classes name. Without models (no catalogue installed) every class is drawn as its box.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/furniture/model.h"
#include "sim/furniture/table.h"

namespace toponav::sim {

/// @brief A furniture table with the models available for it. Immutable once built.
class FurnitureLibrary {
 public:
  /// @brief Boxes only: no class has a model.
  explicit FurnitureLibrary(FurnitureTable table = {});
  /// @brief A table and models (ids not in the table are kept but never drawn).
  FurnitureLibrary(FurnitureTable table, std::vector<FurnitureModel> models);

  /// @brief The table's models from the cache under `cache_root` for the catalogues in
  /// `catalogue_dir`, building the cache first when it does not exist (one line on stderr).
  /// @throws Error when the catalogue folder holds no .sh3f or the cache cannot be written
  static FurnitureLibrary from_cache(FurnitureTable table, const std::filesystem::path& catalogue_dir,
                                     const std::filesystem::path& cache_root);

  /// @brief The process-wide library: default_furniture_table(), default_catalogue_dir(),
  /// default_furniture_cache_dir(); loaded (and the cache built) on first use, thread-safe.
  /// When the catalogue is absent it warns once on stderr and holds no models (boxes).
  static const FurnitureLibrary& shared();

  const FurnitureTable& table() const { return table_; }
  /// @brief A model by catalogue id, or nullptr.
  const FurnitureModel* find(const std::string& id) const;
  /// @brief The class's variants (or its fallback variants) whose every model is available, in
  /// the table's order.
  std::vector<const std::vector<std::string>*> available_variants(const std::string& cls, bool fallback = false) const;
  size_t num_models() const { return models_.size(); }

 private:
  FurnitureTable table_;
  std::map<std::string, FurnitureModel> models_;
};

}  // namespace toponav::sim
