#include "sim/room_graph.h"

#include <algorithm>
#include <map>
#include <set>

namespace toponav::sim {

RoomGraph::RoomGraph(const NavGraph& nav) {
  std::map<int, char> code_of_region;  // first labelled viewpoint in index order wins
  for (const Viewpoint& vp : nav.viewpoints)
    if (vp.region_index >= 0) code_of_region.emplace(vp.region_index, vp.region_code);
  std::map<int, int> node_of_region;
  for (const auto& [index, code] : code_of_region) {
    node_of_region[index] = size();
    nodes_.push_back({index, code});
  }

  std::set<std::pair<int, int>> edge_set;
  const int n = nav.size();
  for (int i = 0; i < n; ++i) {
    const Viewpoint& a = nav.viewpoints[i];
    if (!a.included || a.region_index < 0) continue;
    for (int j = i + 1; j < n; ++j) {
      const Viewpoint& b = nav.viewpoints[j];
      if (!b.included || b.region_index < 0 || b.region_index == a.region_index) continue;
      if (!nav.unobstructed[i][j] && !nav.unobstructed[j][i]) continue;
      const int u = node_of_region[a.region_index], v = node_of_region[b.region_index];
      edge_set.insert({std::min(u, v), std::max(u, v)});
    }
  }
  adjacency_.resize(nodes_.size());
  for (const auto& [u, v] : edge_set) {
    adjacency_[u].push_back(v);
    adjacency_[v].push_back(u);
  }
  for (auto& list : adjacency_) std::sort(list.begin(), list.end());
  num_edges_ = static_cast<int>(edge_set.size());
}

bool RoomGraph::adjacent(int i, int j) const {
  return std::binary_search(adjacency_[i].begin(), adjacency_[i].end(), j);
}

std::vector<std::pair<int, int>> RoomGraph::edges() const {
  std::vector<std::pair<int, int>> out;
  for (int u = 0; u < size(); ++u)
    for (int v : adjacency_[u])
      if (u < v) out.emplace_back(u, v);
  return out;
}

std::optional<int> RoomGraph::find(int region_index) const {
  auto it = std::lower_bound(nodes_.begin(), nodes_.end(), region_index,
                             [](const RoomNode& r, int index) { return r.region_index < index; });
  if (it == nodes_.end() || it->region_index != region_index) return std::nullopt;
  return static_cast<int>(it - nodes_.begin());
}

bool RoomGraph::connected() const {
  if (nodes_.empty()) return true;
  std::vector<char> seen(nodes_.size(), 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  int reached = 1;
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    for (int v : adjacency_[u])
      if (!seen[v]) seen[v] = 1, ++reached, stack.push_back(v);
  }
  return reached == size();
}

}  // namespace toponav::sim
