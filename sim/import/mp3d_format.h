#pragma once
/// @file
/// @brief MatterSim's navigation-graph files, checked strictly: `connectivity.json` (an array of
/// viewpoints with pose, included, unobstructed, visible) and one scan's `pano_info` entries of
/// `vp2room_label.json`. Shared by load_building (a building folder) and import-mp3d.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/building.h"

namespace toponav::sim {

/// @brief The graph of a parsed connectivity file (labels not yet applied).
/// @throws Error naming `file` and the entry on anything malformed
NavGraph parse_connectivity(const nlohmann::json& conn, const std::filesystem::path& file);

/// @brief Applies one scan's pano_info entries (region_index as a decimal string, region_label a
/// known code or "-") to the graph; "-" or a negative index leaves a viewpoint in no room.
/// @throws Error naming `file` and the entry on anything malformed or dangling
void apply_labels(const nlohmann::json& panos, const std::string& scan, const std::filesystem::path& file,
                  NavGraph& g);

}  // namespace toponav::sim
