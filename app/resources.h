#pragma once
/// @file
/// @brief Where toponav finds resources/: TOPONAV_RESOURCES, else the source tree's folder.
#include <filesystem>

namespace toponav::app {

/// @brief The resources folder (env TOPONAV_RESOURCES overrides the compile-time path).
std::filesystem::path resources_dir();

}  // namespace toponav::app
