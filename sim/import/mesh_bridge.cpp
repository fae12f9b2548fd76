#include "sim/import/mesh_bridge.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>
#include <unordered_map>

#include "sim/ray_scene.h"

namespace toponav::sim {
namespace {

using Eigen::Vector3d;

/// The candidate graph: samples joined by the hop test, evaluated lazily and cached.
class HopGraph {
 public:
  HopGraph(const RayScene& scene, const std::vector<Vector3d>& floor, const NavConfig& cfg)
      : scene_(scene), p_(floor), cfg_(cfg), cell_(cfg.max_edge) {
    for (int i = 0; i < static_cast<int>(floor.size()); ++i) grid_[key(cell_of(i))].push_back(i);
    near_.resize(floor.size());
  }

  bool hop(int a, int b) {
    const Vector3d d = p_[a] - p_[b];
    if (a == b || d.head<2>().norm() > cfg_.max_edge || std::abs(d.z()) > cfg_.max_rise) return false;
    const uint64_t k = (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
    auto it = cache_.find(k);
    if (it != cache_.end()) return it->second;
    const Vector3d up(0, 0, cfg_.camera_height);
    const bool free = hop_free(scene_, p_[a] + up, p_[b] + up, cfg_);
    cache_.emplace(k, free);
    return free;
  }

  /// Samples within reach of a (same and neighbouring grid cells), by index; computed once.
  const std::vector<int>& near(int a) {
    if (near_[a]) return *near_[a];
    std::vector<int> out;
    const auto [cx, cy] = cell_of(a);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        auto it = grid_.find(key({cx + dx, cy + dy}));
        if (it == grid_.end()) continue;
        for (int b : it->second)
          if (b != a && (p_[a] - p_[b]).head<2>().norm() <= cfg_.max_edge) out.push_back(b);
      }
    std::sort(out.begin(), out.end());
    near_[a] = std::move(out);
    return *near_[a];
  }

 private:
  std::pair<int, int> cell_of(int i) const {
    return {static_cast<int>(std::floor(p_[i].x() / cell_)), static_cast<int>(std::floor(p_[i].y() / cell_))};
  }
  static uint64_t key(std::pair<int, int> c) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(c.first)) << 32) | static_cast<uint32_t>(c.second);
  }

  const RayScene& scene_;
  const std::vector<Vector3d>& p_;
  const NavConfig& cfg_;
  double cell_;
  std::unordered_map<uint64_t, std::vector<int>> grid_;
  std::unordered_map<uint64_t, bool> cache_;
  std::vector<std::optional<std::vector<int>>> near_;
};

/// Components of the chosen samples under the hop test; component ids per chosen sample.
std::vector<int> components(HopGraph& g, const std::vector<int>& chosen, size_t n, int& count) {
  std::vector<int> slot(n, -1);  // candidate → its position in chosen
  for (size_t i = 0; i < chosen.size(); ++i) slot[chosen[i]] = static_cast<int>(i);
  std::vector<int> comp(chosen.size(), -1);
  count = 0;
  for (size_t s = 0; s < chosen.size(); ++s) {
    if (comp[s] >= 0) continue;
    std::vector<size_t> stack = {s};
    comp[s] = count;
    while (!stack.empty()) {
      const size_t u = stack.back();
      stack.pop_back();
      for (int c : g.near(chosen[u])) {
        const int v = slot[c];
        if (v >= 0 && comp[v] < 0 && g.hop(chosen[u], c)) comp[v] = count, stack.push_back(v);
      }
    }
    ++count;
  }
  return comp;
}

int bridge_chosen(HopGraph& g, size_t n, std::vector<int>& chosen, std::vector<Isolated>& isolated) {
  int added = 0;
  std::vector<char> stuck(n, 0);  // chosen samples whose candidate component holds no other
  for (int iter = 0; iter < 100000; ++iter) {
    int count = 0;
    const std::vector<int> comp = components(g, chosen, n, count);
    std::vector<int> size(count, 0);
    std::vector<char> comp_stuck(count, 0);
    for (size_t i = 0; i < chosen.size(); ++i) {
      ++size[comp[i]];
      if (stuck[chosen[i]]) comp_stuck[comp[i]] = 1;
    }
    int a = -1, open = 0;
    for (int c = 0; c < count; ++c)
      if (!comp_stuck[c]) {
        ++open;
        if (a < 0 || size[c] < size[a]) a = c;
      }
    // The last open component cannot reach a stuck one either: nothing left to join.
    if (open <= 1) break;
    std::vector<int> owner(n, -1);  // chosen sample → its component
    for (size_t i = 0; i < chosen.size(); ++i) owner[chosen[i]] = comp[i];
    std::vector<int> parent(n, -2), seen;
    std::queue<int> q;
    for (size_t i = 0; i < chosen.size(); ++i)
      if (comp[i] == a) parent[chosen[i]] = -1, q.push(chosen[i]), seen.push_back(chosen[i]);
    int reached = -1;
    while (!q.empty() && reached < 0) {
      const int u = q.front();
      q.pop();
      for (int v : g.near(u)) {
        if (parent[v] != -2 || !g.hop(u, v)) continue;
        parent[v] = u;
        seen.push_back(v);
        if (owner[v] >= 0 && owner[v] != a) {
          reached = v;
          break;
        }
        q.push(v);
      }
    }
    if (reached < 0) {
      Isolated iso;
      for (size_t i = 0; i < chosen.size(); ++i)
        if (comp[i] == a) stuck[chosen[i]] = 1, iso.chosen.push_back(chosen[i]);
      iso.reach = seen;
      isolated.push_back(std::move(iso));
      continue;
    }
    for (int v = parent[reached]; v >= 0 && owner[v] < 0; v = parent[v]) chosen.push_back(v), ++added;
  }
  return added;
}

}  // namespace

int bridge_viewpoints(const RayScene& scene, const std::vector<Vector3d>& floor, const NavConfig& cfg,
                      std::vector<int>& chosen, std::vector<Isolated>& isolated) {
  HopGraph graph(scene, floor, cfg);
  return bridge_chosen(graph, floor.size(), chosen, isolated);
}

}  // namespace toponav::sim
