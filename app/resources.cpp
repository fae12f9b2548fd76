#include "app/resources.h"

#include <cstdlib>

namespace toponav::app {

std::filesystem::path resources_dir() {
  if (const char* env = std::getenv("TOPONAV_RESOURCES"); env && *env) return env;
  return TOPONAV_RESOURCE_DIR;
}

}  // namespace toponav::app
