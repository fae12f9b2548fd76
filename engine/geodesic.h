#pragma once
/// @file
/// @brief Shortest paths over a navigation graph: Dijkstra over `unobstructed` edges between
/// included viewpoints, weighted by the distance between pose translations (DESIGN.md Metrics).
#include <functional>
#include <limits>
#include <queue>
#include <utility>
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

/// @brief What the shortest-path search leaves: per vertex its distance, the vertex it was reached
/// from (-1 at a source or when unreachable) and the source it was reached from.
struct ShortestPaths {
  std::vector<double> distance;  //!< kUnreachable when not reached
  std::vector<int> parent;
  std::vector<int> source;
  int stopped_at = -1;           //!< the vertex at which `stop` ended the search, or -1
};

/// @brief The engine's one shortest-path routine: multi-source Dijkstra over vertices 0..n-1.
/// `for_each_edge(u, visit)` calls `visit(v, length)` for every edge out of u; `stop(u)` is asked
/// when u is settled and ends the search when it returns true. Pops are ordered by (distance,
/// index) and ties keep the first path found, so the result is deterministic.
template <class Edges, class Stop>
ShortestPaths dijkstra(int n, const std::vector<int>& sources, Edges&& for_each_edge, Stop&& stop) {
  ShortestPaths r;
  r.distance.assign(static_cast<size_t>(n), kUnreachable);
  r.parent.assign(static_cast<size_t>(n), -1);
  r.source.assign(static_cast<size_t>(n), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (int s : sources) {
    r.distance[s] = 0.0;
    r.source[s] = s;
    q.push({0.0, s});
  }
  while (!q.empty()) {
    const double d = q.top().first;  // not a structured binding: clang 14 cannot capture those
    const int u = q.top().second;
    q.pop();
    if (d > r.distance[u]) continue;  // a stale entry
    if (stop(u)) {
      r.stopped_at = u;
      return r;
    }
    for_each_edge(u, [&](int v, double length) {
      const double nd = d + length;
      if (nd < r.distance[v]) {
        r.distance[v] = nd;
        r.parent[v] = u;
        r.source[v] = r.source[u];
        q.push({nd, v});
      }
    });
  }
  return r;
}

/// @brief As above, searching the whole graph.
template <class Edges>
ShortestPaths dijkstra(int n, const std::vector<int>& sources, Edges&& for_each_edge) {
  return dijkstra(n, sources, std::forward<Edges>(for_each_edge), [](int) { return false; });
}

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
