#include "engine/geodesic.h"

#include <queue>

namespace toponav::engine {

DistanceField distance_field(const sim::NavGraph& g, const std::vector<int>& sources) {
  const int n = g.size();
  DistanceField f;
  f.distance.assign(n, kUnreachable);
  f.next_hop.assign(n, -1);
  f.nearest.assign(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (int s : sources) {
    if (s < 0 || s >= n || !g.viewpoints[s].included) continue;
    f.distance[s] = 0.0;
    f.nearest[s] = s;
    q.push({0.0, s});
  }
  while (!q.empty()) {
    const auto [d, u] = q.top();
    q.pop();
    if (d > f.distance[u]) continue;
    for (int v : g.neighbours(u)) {
      const double nd = d + (g.viewpoints[u].position - g.viewpoints[v].position).norm();
      if (nd < f.distance[v]) {  // ties keep the first found: pops are ordered by (d, index)
        f.distance[v] = nd;
        f.next_hop[v] = u;
        f.nearest[v] = f.nearest[u];
        q.push({nd, v});
      }
    }
  }
  return f;
}

std::vector<int> shortest_path(const sim::NavGraph& g, int from, const std::vector<int>& targets) {
  const DistanceField f = distance_field(g, targets);
  std::vector<int> path;
  if (from < 0 || from >= g.size() || f.distance[from] == kUnreachable) return path;
  for (int v = from; v >= 0; v = f.next_hop[v]) {
    path.push_back(v);
    if (f.distance[v] == 0.0) break;
  }
  return path;
}

double path_length(const sim::NavGraph& g, const std::vector<int>& t) {
  double len = 0.0;
  for (size_t i = 1; i < t.size(); ++i) len += (g.viewpoints[t[i]].position - g.viewpoints[t[i - 1]].position).norm();
  return len;
}

std::vector<int> viewpoints_of_type(const sim::NavGraph& g, char code) {
  std::vector<int> out;
  for (int i = 0; i < g.size(); ++i)
    if (g.viewpoints[i].included && g.viewpoints[i].region_index >= 0 && g.viewpoints[i].region_code == code)
      out.push_back(i);
  return out;
}

std::vector<int> viewpoints_of_region(const sim::NavGraph& g, int region_index) {
  std::vector<int> out;
  for (int i = 0; i < g.size(); ++i)
    if (g.viewpoints[i].included && g.viewpoints[i].region_index == region_index) out.push_back(i);
  return out;
}

}  // namespace toponav::engine
