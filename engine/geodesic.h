#pragma once
/// @file
/// @brief Shortest paths over a navigation graph: Dijkstra over `unobstructed` edges between
/// included viewpoints, weighted by the distance between pose translations (DESIGN.md Metrics).
#include <limits>
#include <vector>

#include "sim/building.h"

namespace toponav::engine {

inline constexpr double kUnreachable = std::numeric_limits<double>::infinity();

/// @brief Distances (m) from the nearest of `sources` to every viewpoint, and for each viewpoint
/// the next hop towards that nearest source (-1 at a source or when unreachable).
struct DistanceField {
  std::vector<double> distance;   //!< m; kUnreachable when not reachable
  std::vector<int> next_hop;      //!< neighbour one hop closer to the nearest source
  std::vector<int> nearest;       //!< the source reached, -1 when unreachable
};

/// @brief Multi-source Dijkstra from `sources` (viewpoint indices); deterministic (queue pops
/// are ordered by distance, then index).
DistanceField distance_field(const sim::NavGraph& g, const std::vector<int>& sources);

/// @brief The shortest path from `from` to the nearest of `targets` (both ends included);
/// empty when none is reachable.
std::vector<int> shortest_path(const sim::NavGraph& g, int from, const std::vector<int>& targets);

/// @brief Length in metres of a trajectory of viewpoint indices (consecutive entries equal or
/// neighbours), along pose translations.
double path_length(const sim::NavGraph& g, const std::vector<int>& trajectory);

/// @brief Included viewpoints whose region has type `code`.
std::vector<int> viewpoints_of_type(const sim::NavGraph& g, char code);

/// @brief Included viewpoints of region `region_index`.
std::vector<int> viewpoints_of_region(const sim::NavGraph& g, int region_index);

}  // namespace toponav::engine
