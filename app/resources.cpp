#include "app/resources.h"

#include <cstdlib>

#include "sim/render/texture_store.h"

namespace toponav::app {
namespace fs = std::filesystem;

namespace {

/// The variable's value, or "" when unset or empty.
std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

fs::path furniture_cache_root() {
  if (const std::string c = env("TOPONAV_FURNITURE_CACHE"); !c.empty()) return c;
  if (const std::string xdg = env("XDG_CACHE_HOME"); !xdg.empty()) return fs::path(xdg) / "toponav" / "furniture";
  if (const std::string home = env("HOME"); !home.empty()) return fs::path(home) / ".cache" / "toponav" / "furniture";
  return fs::temp_directory_path() / "toponav-furniture";
}

}  // namespace

fs::path resources_dir() {
  if (const std::string r = env("TOPONAV_RESOURCES"); !r.empty()) return r;
  return TOPONAV_RESOURCE_DIR;
}

sim::FurnitureConfig furniture_config() {
  sim::FurnitureConfig c;
  const std::string catalogue = env("TOPONAV_FURNITURE_CATALOGUE");
  c.catalogue = catalogue.empty() ? fs::path(sim::kDebianFurnitureCatalogue) : fs::path(catalogue);
  c.cache = furniture_cache_root();
  c.table = resources_dir() / "furniture_classes.json";
  return c;
}

std::shared_ptr<const sim::FurnitureLibrary> load_furniture_library() {
  return std::make_shared<const sim::FurnitureLibrary>(sim::FurnitureLibrary::load(furniture_config()));
}

std::shared_ptr<sim::TextureStore> furniture_textures() {
  return std::make_shared<sim::TextureStore>(furniture_config().cache);
}

}  // namespace toponav::app
