// toponav furniture-cache: builds the shared furniture model cache (sim/furniture_cache.h).
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "app/commands.h"
#include "app/resources.h"
#include "core/output_path.h"
#include "sim/furniture/cache.h"
#include "sim/furniture/table.h"

namespace toponav::app {
namespace fs = std::filesystem;

int cmd_furniture_cache(const FurnitureCacheArgs& a) {
  const sim::FurnitureConfig furniture = furniture_config();
  sim::FurnitureCacheConfig cfg;
  cfg.catalogue_dir = a.catalogue.empty() ? furniture.catalogue : fs::path(a.catalogue);
  // The cache root holds shared textures and one folder per cache version, nothing else.
  const toponav::OutputLayout layout{{"textures", /*folder=*/true}, {"v*", /*folder=*/true}};
  cfg.root = toponav::check_output_folder(a.out.empty() ? furniture.cache : fs::path(a.out), layout, a.force);
  cfg.model_ids = sim::load_furniture_table(furniture.table).model_ids();
  const fs::path dir = sim::furniture_cache_dir(cfg);
  if (!a.force && fs::exists(dir / "index.json")) {
    const auto index = sim::read_furniture_cache_index(dir);
    std::printf("furniture-cache: up to date: %zu models in %s\n", index.models.size(), dir.string().c_str());
    return 0;
  }
  const bool tty = ::isatty(2);
  const auto t0 = std::chrono::steady_clock::now();
  const auto index = sim::build_furniture_cache(cfg, [&](int done, int total) {
    if (tty) std::fprintf(stderr, "\rfurniture-cache: %d/%d models", done, total);
  });
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  size_t before = 0, after = 0;
  for (const auto& m : index.models) before += m.source_triangles, after += m.triangles;
  std::fprintf(stderr, "%s", tty ? "\n" : "");
  std::printf("furniture-cache: %zu models, %zu -> %zu triangles, in %.1f s -> %s\n", index.models.size(), before,
              after, secs, dir.string().c_str());
  for (const auto& id : index.missing) std::printf("furniture-cache: not found or unreadable: %s\n", id.c_str());
  return 0;
}

}  // namespace toponav::app
