#pragma once
/// @file
/// @brief Decimation of furniture models with meshoptimizer (kept private to the .cpp).
#include <cstddef>

#include "sim/furniture/model.h"

namespace toponav::sim {

/// @brief Reduces `m` to at most `max_triangles` triangles, keeping UVs and materials.
///
/// Each material gets a share of the budget (half by triangle count, half by area), so thin parts
/// such as leaves are not the first to vanish. Per material, meshopt_simplify first (edge
/// collapses that keep UV seams), allowing an error up to 10 % of the model's size; catalogue
/// models are often soups of many small parts that edge collapses cannot shrink enough, so
/// meshopt_simplifySloppy finishes the job when needed. Unused vertices are dropped and the rest
/// renumbered in order of first use, so the result is deterministic. Degenerate triangles are
/// removed whatever the count.
void decimate(FurnitureModel& m, size_t max_triangles);

}  // namespace toponav::sim
