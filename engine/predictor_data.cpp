#include "engine/predictor_data.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/error.h"
#include "engine/geodesic.h"
#include "sim/building_io.h"
#include "sim/region_codes.h"

namespace toponav::engine {
namespace fs = std::filesystem;

namespace {
constexpr long kExpansionBudget = 200000;  //!< DFS steps per enumeration (dense graphs stay bounded)

/// Hops from every room to `to` (-1: not connected), by the engine's one shortest-path routine.
std::vector<int> hops_to(const PredictorGraph& g, int to) {
  const ShortestPaths p = dijkstra(g.size(), {to}, [&](int u, auto&& visit) {
    for (int v : g.adjacent[static_cast<size_t>(u)]) visit(v, 1.0);
  });
  std::vector<int> d;
  for (double x : p.distance) d.push_back(std::isfinite(x) ? static_cast<int>(x) : -1);
  return d;
}
}  // namespace

bool PredictorGraph::linked(int a, int b) const {
  const auto& n = adjacent[static_cast<size_t>(a)];
  return std::binary_search(n.begin(), n.end(), b);
}

PredictorGraph predictor_graph(const sim::RoomGraph& g, std::string building) {
  PredictorGraph p;
  p.building = std::move(building);
  for (int i = 0; i < g.size(); ++i) {
    p.type.push_back(sim::region_code_index(g.node(i).code).value_or(sim::kOtherRoomIndex));
    p.adjacent.push_back(g.neighbours(i));
  }
  return p;
}

std::vector<PredictorGraph> load_predictor_graphs(const fs::path& dir) {
  std::vector<PredictorGraph> out;
  for (const fs::path& d : sim::list_building_folders(dir)) {
    const std::string id = d.filename().string();
    PredictorGraph g = predictor_graph(sim::RoomGraph(sim::load_nav_graph(d, id)), id);
    const bool has_edge = std::any_of(g.adjacent.begin(), g.adjacent.end(), [](const auto& a) { return !a.empty(); });
    if (g.size() >= 2 && has_edge) out.push_back(std::move(g));
  }
  if (out.empty()) throw toponav::Error(dir.string(), "no building with a room graph of two or more rooms");
  return out;
}

std::vector<std::vector<int>> simple_paths(const PredictorGraph& g, int from, int to, const std::vector<bool>& blocked,
                                           int limit, int max_rooms, models::Rng* rng) {
  std::vector<std::vector<int>> out;
  std::vector<bool> on(static_cast<size_t>(g.size()), false);
  for (size_t i = 0; i < blocked.size() && i < on.size(); ++i) on[i] = blocked[i];
  on[static_cast<size_t>(from)] = true;
  std::vector<int> path;
  long budget = kExpansionBudget;
  std::function<void(int)> dfs = [&](int u) {
    if (static_cast<int>(out.size()) >= limit || --budget < 0) return;
    if (u == to) {
      out.push_back(path);
      return;
    }
    if (static_cast<int>(path.size()) >= max_rooms) return;
    std::vector<int> next = g.adjacent[static_cast<size_t>(u)];
    if (rng)
      for (int i = static_cast<int>(next.size()) - 1; i > 0; --i) std::swap(next[static_cast<size_t>(i)], next[static_cast<size_t>(rng->index(i + 1))]);
    for (int v : next) {
      if (on[static_cast<size_t>(v)]) continue;
      on[static_cast<size_t>(v)] = true;
      path.push_back(v);
      dfs(v);
      path.pop_back();
      on[static_cast<size_t>(v)] = false;
    }
  };
  dfs(from);
  return out;
}

models::CggnTarget target_of(const PredictorGraph& g, const std::vector<int>& observed_rooms,
                             const std::vector<int>& next, int new_nodes) {
  models::CggnTarget t;
  std::vector<int> earlier = observed_rooms;
  for (size_t k = 0; k < next.size() && static_cast<int>(k) < new_nodes; ++k) {
    const int room = next[k];
    t.classes.push_back(g.type[static_cast<size_t>(room)]);
    std::vector<int> links;
    for (size_t j = 0; j < earlier.size(); ++j)
      if (g.linked(room, earlier[j])) links.push_back(static_cast<int>(j));
    t.links.push_back(std::move(links));
    earlier.push_back(room);
  }
  return t;
}

PredictorSample draw_sample(const std::vector<PredictorGraph>& graphs, models::Rng& rng, const SampleOptions& o) {
  for (int attempt = 0;; ++attempt) {
    if (attempt > 100000) throw toponav::Error("graph predictor", "no two connected rooms found to draw a sample from");
    PredictorSample s;
    s.graph = rng.index(static_cast<int>(graphs.size()));
    const PredictorGraph& g = graphs[static_cast<size_t>(s.graph)];
    const int start = rng.index(g.size());
    int end = rng.index(g.size() - 1);
    if (end >= start) ++end;
    const bool nearest = o.nearest_share > 0.0 && rng.uniform() < o.nearest_share;
    if (nearest) {  // the drawn end's type, its room nearest the start (ties: the first found)
      const std::vector<int> from_start = hops_to(g, start);
      int best = -1;
      for (int r = 0; r < g.size(); ++r)
        if (r != start && g.type[static_cast<size_t>(r)] == g.type[static_cast<size_t>(end)] && from_start[static_cast<size_t>(r)] > 0 &&
            (best < 0 || from_start[static_cast<size_t>(r)] < from_start[static_cast<size_t>(best)]))
          best = r;
      if (best < 0) continue;
      end = best;
    }
    if (nearest || (o.shortest_share > 0.0 && rng.uniform() < o.shortest_share)) {
      const std::vector<int> hops = hops_to(g, end);
      if (hops[static_cast<size_t>(start)] < 0) continue;  // not connected: draw again
      s.path = {start};
      while (s.path.back() != end) {
        std::vector<int> closer;
        for (int v : g.adjacent[static_cast<size_t>(s.path.back())])
          if (hops[static_cast<size_t>(v)] == hops[static_cast<size_t>(s.path.back())] - 1) closer.push_back(v);
        s.path.push_back(closer[static_cast<size_t>(rng.index(static_cast<int>(closer.size())))]);
      }
    } else {
      const auto paths = simple_paths(g, start, end, {}, o.path_limit, o.max_nodes + o.new_nodes, &rng);
      if (paths.empty()) continue;  // not connected: draw again
      s.path = {start};
      const auto& p = paths[static_cast<size_t>(rng.index(static_cast<int>(paths.size())))];
      s.path.insert(s.path.end(), p.begin(), p.end());
    }
    const int len = static_cast<int>(s.path.size());
    s.observed = 1 + rng.index(std::min(len - 1, o.max_nodes));
    const std::vector<int> observed(s.path.begin(), s.path.begin() + s.observed);
    const std::vector<int> next(s.path.begin() + s.observed, s.path.end());

    models::CggnGraph& in = s.input;
    in.observed = s.observed;
    in.current = s.observed - 1;
    in.destination = g.type[static_cast<size_t>(end)];
    for (int i = 0; i + 1 < s.observed; ++i) in.edges.emplace_back(i, i + 1);
    in.features.assign(static_cast<size_t>(s.observed * o.classes), 0.0f);
    const bool soft = rng.uniform() < o.soft_share;
    for (int i = 0; i < s.observed; ++i) {
      float* f = &in.features[static_cast<size_t>(i * o.classes)];
      const int truth = g.type[static_cast<size_t>(observed[static_cast<size_t>(i)])];
      if (!soft) {
        f[truth] = 1.0f;
        continue;
      }
      const double kappa = 1.0 + 4.0 * rng.uniform();
      double top = -1e30;
      std::vector<double> z(static_cast<size_t>(o.classes));
      for (int c = 0; c < o.classes; ++c) top = std::max(top, z[static_cast<size_t>(c)] = (c == truth ? kappa : 0.0) + rng.normal());
      double sum = 0.0;
      for (auto& v : z) sum += v = std::exp(v - top);
      for (int c = 0; c < o.classes; ++c) f[c] = static_cast<float>(z[static_cast<size_t>(c)] / sum);
    }
    s.target = target_of(g, observed, next, o.new_nodes);
    return s;
  }
}

}  // namespace toponav::engine
