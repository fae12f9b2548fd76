#include "engine/prediction.h"

#include <algorithm>

#include "sim/region_codes.h"

namespace toponav::engine {
namespace {

constexpr int N = sim::kNumRegionCodes;

std::vector<std::vector<double>> chain_edges(const std::vector<double>& links) {
  // node k+1 (k = 0: current room) links to node k with probability links[k]
  std::vector<std::vector<double>> e(links.size() + 1);
  for (size_t i = 0; i < e.size(); ++i) e[i].assign(i, 0.0);
  for (size_t k = 0; k < links.size(); ++k) e[k + 1][k] = links[k];
  return e;
}

class Oracle final : public OraclePredictor {
 public:
  Prediction predict(const PredictionInput&, const OracleQuery& q) const override {
    Prediction p;
    p.source = name();
    const sim::NavGraph& g = q.truth->nav();
    int region = g.viewpoints[q.viewpoint].region_index;
    std::vector<double> links;
    for (int v = q.viewpoint; v >= 0 && static_cast<int>(p.nodes.size()) < kMaxImagined;
         v = q.to_goal->next_hop[v]) {
      const int r = g.viewpoints[v].region_index;
      if (r != region && r >= 0) {
        p.nodes.push_back({one_hot(g.viewpoints[v].region_code), r});
        links.push_back(1.0);
        region = r;
      }
    }
    p.edge_probs = chain_edges(links);
    return p;
  }
  std::string name() const override { return "oracle (G*): true rooms on the shortest path ahead"; }
};

class TypeMarkov final : public Predictor {
 public:
  TypeMarkov(const TypeMarkovTable& t, std::string file) : probs_(t.probabilities()), file_(std::move(file)) {}
  Prediction predict(const PredictionInput& in) const override {
    Prediction p;
    p.source = name();
    const auto gi = sim::region_code_index(in.goal);
    if (!gi) return p;
    const MarkovChain chain = type_markov_chain(probs_, in.current_distribution(), *gi, kMaxImagined, true);
    for (const auto& d : chain.nodes) p.nodes.push_back({d, -1});
    const std::vector<double>& links = chain.links;
    p.edge_probs = chain_edges(links);
    return p;
  }
  std::string name() const override {
    return "type-markov (stand-in for the learned graph predictor)" + (file_.empty() ? "" : ", table " + file_);
  }

 private:
  std::vector<double> probs_;  //!< P(next | cur, goal), TypeMarkovTable layout
  std::string file_;           //!< "" = the shipped table
};

}  // namespace

MarkovChain type_markov_chain(const std::vector<double>& probs, ClassDistribution cur, int goal, int max_nodes,
                              bool stop_at_goal) {
  MarkovChain m;
  const char goal_code = sim::kRegionCodes[goal].code;
  double p_continue = 1.0 - cur[goal];  // the walk goes on only while not yet at the goal type
  for (int k = 0; k < max_nodes && (!stop_at_goal || argmax_code(cur) != goal_code); ++k) {
    ClassDistribution next(N, 0.0);
    for (int c = 0; c < N; ++c) {
      if (cur[c] <= 0) continue;
      const double* d = &probs[(c * N + goal) * N];
      for (int n = 0; n < N; ++n) next[n] += cur[c] * d[n];
    }
    m.nodes.push_back(next);
    m.links.push_back(p_continue);
    p_continue *= 1.0 - next[goal];
    cur = next;
  }
  return m;
}

std::unique_ptr<OraclePredictor> make_oracle_predictor() { return std::make_unique<Oracle>(); }
std::unique_ptr<Predictor> make_type_markov_predictor(TypeMarkovTable table, const std::string& table_file) {
  return std::make_unique<TypeMarkov>(table, table_file);
}

}  // namespace toponav::engine
