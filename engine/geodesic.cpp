#include "engine/geodesic.h"


namespace toponav::engine {

DistanceField distance_field(const sim::NavGraph& g, const std::vector<int>& sources) {
  const int n = g.size();
  std::vector<int> valid;
  for (int s : sources)
    if (s >= 0 && s < n && g.viewpoints[s].included) valid.push_back(s);
  ShortestPaths p = dijkstra(n, valid, [&](int u, const auto& visit) {
    for (int v : g.neighbours(u)) visit(v, (g.viewpoints[u].position - g.viewpoints[v].position).norm());
  });
  return {std::move(p.distance), std::move(p.parent), std::move(p.source)};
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
