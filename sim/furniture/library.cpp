#include "sim/furniture/library.h"

#include <chrono>
#include <cstdio>

#include "sim/error.h"
#include "sim/furniture/cache.h"
#include "sim/furniture/catalogue.h"
#include "sim/render/texture_store.h"

namespace toponav::sim {
namespace fs = std::filesystem;

FurnitureLibrary::FurnitureLibrary(FurnitureTable table) : table_(std::move(table)) {}

FurnitureLibrary::FurnitureLibrary(FurnitureTable table, std::vector<FurnitureModel> models,
                                   std::shared_ptr<TextureStore> textures)
    : table_(std::move(table)), textures_(std::move(textures)) {
  for (FurnitureModel& m : models) {
    const std::string id = m.id;
    models_.emplace(id, std::move(m));
  }
}

FurnitureLibrary FurnitureLibrary::from_cache(FurnitureTable table, const fs::path& catalogue_dir,
                                              const fs::path& cache_root) {
  FurnitureCacheConfig cfg;
  cfg.catalogue_dir = catalogue_dir;
  cfg.root = cache_root;
  cfg.model_ids = table.model_ids();
  const fs::path dir = furniture_cache_dir(cfg);
  FurnitureCacheIndex index;
  if (fs::exists(dir / "index.json")) {
    index = read_furniture_cache_index(dir);
  } else {
    // Before the progress line: a root that can never hold the cache is the error, not a late
    // "cannot create" after it.
    std::error_code ec;
    for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
      if (fs::exists(p, ec)) {
        if (!fs::is_directory(p, ec))
          throw Error(cache_root.string(), "furniture cache root (TOPONAV_FURNITURE_CACHE): " + p.string() +
                                               " is a file, not a folder");
        break;
      }
      if (p == p.parent_path()) break;
    }
    std::fprintf(stderr, "toponav: building the furniture cache %s (once) ...\n", dir.string().c_str());
    const auto t0 = std::chrono::steady_clock::now();
    index = build_furniture_cache(cfg);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "toponav: furniture cache: %zu models in %.1f s\n", index.models.size(), s);
  }
  std::vector<FurnitureModel> models;
  for (const CachedModelInfo& info : index.models) models.push_back(load_cached_model(index, info));
  return FurnitureLibrary(std::move(table), std::move(models), std::make_shared<TextureStore>(cache_root));
}

FurnitureLibrary FurnitureLibrary::load(const FurnitureConfig& config) {
  if (catalogue_files(config.catalogue).empty())
    throw Error(config.catalogue.string(),
                "no furniture catalogue (.sh3f) here: install the Debian package sweethome3d-furniture");
  return from_cache(load_furniture_table(config.table), config.catalogue, config.cache);
}

const FurnitureModel* FurnitureLibrary::find(const std::string& id) const {
  const auto it = models_.find(id);
  return it == models_.end() ? nullptr : &it->second;
}

std::vector<const std::vector<std::string>*> FurnitureLibrary::available_variants(const std::string& cls,
                                                                                 bool fallback) const {
  std::vector<const std::vector<std::string>*> out;
  const auto it = table_.classes.find(cls);
  if (it == table_.classes.end()) return out;
  for (const auto& v : fallback ? it->second.fallback : it->second.variants) {
    bool ok = true;
    for (const std::string& id : v) ok = ok && find(id);
    if (ok) out.push_back(&v);
  }
  return out;
}

}  // namespace toponav::sim
