#include "engine/learned_prediction.h"

#include <algorithm>

#include "core/error.h"
#include "engine/geodesic.h"
#include "models/weights_io.h"
#include "sim/region_codes.h"

namespace toponav::engine {
namespace {

class CggnPredictor final : public Predictor {
 public:
  CggnPredictor(std::shared_ptr<const models::Cggn> net, std::string label) : net_(std::move(net)), label_(std::move(label)) {}

  Prediction predict(const PredictionInput& in) const override {
    Prediction p;
    p.source = name();
    const auto gi = sim::region_code_index(in.goal);
    if (!gi || in.current_room < 0 || argmax_code(in.current_distribution()) == in.goal) return p;
    const auto [graph, rooms] = cggn_input(in, net_->config());
    const models::CggnPrediction out = net_->predict(graph);
    const int n = out.observed;
    int keep = 0;
    for (const auto& probs : out.node_probs) {
      ++keep;
      ClassDistribution d(probs.begin(), probs.end());
      p.nodes.push_back({d, -1});
      if (argmax_code(d) == in.goal) break;
    }
    // [current room, node 0, ...]: node t links to the current room (observed index graph.current)
    // and to earlier imagined nodes (n + u)
    p.edge_probs.assign(static_cast<size_t>(keep) + 1, {});
    for (size_t i = 0; i < p.edge_probs.size(); ++i) p.edge_probs[i].assign(i, 0.0);
    for (size_t q = 0; q < out.pairs.size(); ++q) {
      const auto [t, j] = out.pairs[q];
      if (t >= keep) continue;
      if (j == graph.current) p.edge_probs[static_cast<size_t>(t) + 1][0] = out.edge_probability(q);
      else if (j >= n) p.edge_probs[static_cast<size_t>(t) + 1][static_cast<size_t>(j - n) + 1] = out.edge_probability(q);
    }
    return p;
  }
  std::string name() const override { return "cggn (learned graph predictor, " + label_ + ")"; }

 private:
  std::shared_ptr<const models::Cggn> net_;
  std::string label_;
};

}  // namespace

std::pair<models::CggnGraph, std::vector<int>> cggn_input(const PredictionInput& in, const models::CggnConfig& c) {
  const SceneGraph& sg = *in.graph;
  const int R = static_cast<int>(sg.rooms.size());
  std::vector<int> rooms;
  if (R <= c.max_nodes) {
    for (int r = 0; r < R; ++r) rooms.push_back(r);
  } else {  // the max_nodes rooms fewest hops away (ties: lower index), then in creation order
    std::vector<std::vector<int>> adj(static_cast<size_t>(R));
    for (const auto& [a, b] : sg.room_edges) adj[static_cast<size_t>(a)].push_back(b), adj[static_cast<size_t>(b)].push_back(a);
    dijkstra(
        R, {in.current_room},
        [&](int u, auto&& visit) {
          for (int v : adj[static_cast<size_t>(u)]) visit(v, 1.0);
        },
        [&](int u) {
          rooms.push_back(u);
          return static_cast<int>(rooms.size()) >= c.max_nodes;
        });
    std::sort(rooms.begin(), rooms.end());
  }
  std::vector<int> index(static_cast<size_t>(R), -1);
  for (size_t i = 0; i < rooms.size(); ++i) index[static_cast<size_t>(rooms[i])] = static_cast<int>(i);
  models::CggnGraph g;
  g.observed = static_cast<int>(rooms.size());
  g.current = index[static_cast<size_t>(in.current_room)];
  g.destination = *sim::region_code_index(in.goal);
  for (int r : rooms) {
    const ClassDistribution& p = sg.rooms[static_cast<size_t>(r)].probs;
    for (int k = 0; k < c.classes; ++k) g.features.push_back(static_cast<float>(p[static_cast<size_t>(k)]));
  }
  for (const auto& [a, b] : sg.room_edges)
    if (index[static_cast<size_t>(a)] >= 0 && index[static_cast<size_t>(b)] >= 0)
      g.edges.emplace_back(index[static_cast<size_t>(a)], index[static_cast<size_t>(b)]);
  return {std::move(g), std::move(rooms)};
}

void check_predictor_classes(const models::Cggn& net, const std::filesystem::path& file) {
  if (net.config().classes != sim::kNumRegionCodes)
    throw toponav::Error(file.string(), "predicts " + std::to_string(net.config().classes) + " room classes, not the " +
                                            std::to_string(sim::kNumRegionCodes) + " region codes");
}

std::shared_ptr<const Predictor> make_cggn_predictor(std::shared_ptr<const models::Cggn> net, std::string label) {
  return std::make_shared<const CggnPredictor>(std::move(net), std::move(label));
}

std::shared_ptr<const Predictor> load_cggn_predictor(const std::filesystem::path& file) {
  auto net = std::make_shared<const models::Cggn>(models::Cggn::load(file));
  check_predictor_classes(*net, file);
  return make_cggn_predictor(std::move(net), models::weights_label(file));
}

}  // namespace toponav::engine
