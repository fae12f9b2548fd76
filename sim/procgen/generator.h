#pragma once
/// @file
/// @brief The procedural building generator: a pure function of (split, seed, k) and its one
/// explicit input, the FurnitureLibrary (table, models and texture store; see library.h). It reads
/// no environment variable and no process-wide state.
#include <cstdint>
#include <string>

#include "sim/building.h"
#include "sim/procgen/layout.h"

namespace toponav::sim {

class FurnitureLibrary;

/// @brief Default building counts of a split, mirroring MP3D: 61 train / 11 val / 18 test.
int default_split_count(const std::string& split);

/// @brief The id of building k of (split, seed): a pure function of the three.
std::string generated_building_id(const std::string& split, uint64_t seed, int k);

/// @brief The plan of building k (room program, rectangles, openings, flights, furniture).
/// `attempt` > 0 draws a different plan for the same (split, seed, k) (used when a plan fails).
/// Furnished from `lib`.
Layout generate_layout(const std::string& split, uint64_t seed, int k, int attempt, const FurnitureLibrary& lib);

/// @brief The full building: plan → mesh → viewpoints → navigability. Retries the plan (with
/// attempt = 1, 2, ...) until every room holds its minimum furniture, the navigation graph is
/// connected and every room has a viewpoint. Throws sim::Error if no attempt succeeds (never
/// seen in practice). Furnished from `lib`: the buildings of a (split, seed, k) are the same
/// wherever the same library is passed; the mesh's texture store is lib.textures().
Building generate_building(const std::string& split, uint64_t seed, int k, const FurnitureLibrary& lib);

}  // namespace toponav::sim
