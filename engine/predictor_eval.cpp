#include "engine/predictor_eval.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "engine/prediction.h"
#include "models/parallel.h"

namespace toponav::engine {
namespace {

/// The most frequent of `draws` edge vectors (ties: the one drawn first).
std::vector<bool> mode_of(const std::vector<std::vector<bool>>& draws) {
  std::map<std::vector<bool>, std::pair<int, int>> count;  // vector → (count, first index)
  for (size_t i = 0; i < draws.size(); ++i) {
    auto [it, fresh] = count.try_emplace(draws[i], 0, static_cast<int>(i));
    ++it->second.first;
  }
  const auto best = std::max_element(count.begin(), count.end(), [](const auto& a, const auto& b) {
    return a.second.first != b.second.first ? a.second.first < b.second.first : a.second.second > b.second.second;
  });
  return best->first;
}

std::vector<int> top_k(const std::vector<float>& p, int k) {
  std::vector<int> idx(p.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return p[static_cast<size_t>(a)] > p[static_cast<size_t>(b)]; });
  idx.resize(std::min<size_t>(static_cast<size_t>(k), idx.size()));
  return idx;
}

}  // namespace

void score_sample(const GeneratedGraph& g, int observed, const std::vector<models::CggnTarget>& truths, double sums[6]) {
  double best1 = -1, best5 = 0;
  size_t chosen = 0;
  for (size_t c = 0; c < truths.size(); ++c) {
    const auto& t = truths[c];
    int hit1 = 0, hit5 = 0;
    for (size_t k = 0; k < t.classes.size(); ++k) {
      const auto top = top_k(g.node_probs[k], 5);
      hit1 += top[0] == t.classes[k];
      hit5 += std::find(top.begin(), top.end(), t.classes[k]) != top.end();
    }
    const double n = static_cast<double>(std::max<size_t>(1, t.classes.size()));
    if (hit1 / n > best1) best1 = hit1 / n, chosen = c;
    best5 = std::max(best5, hit5 / n);
  }
  sums[0] += best1, sums[1] += best5;
  const auto& t = truths[chosen];
  size_t p = 0;
  for (size_t k = 0; k < g.node_probs.size(); ++k)
    for (int j = 0; j < observed + static_cast<int>(k); ++j, ++p) {
      if (k >= t.classes.size()) continue;
      const bool truth = std::find(t.links[k].begin(), t.links[k].end(), j) != t.links[k].end();
      const bool pred = g.edges[p];
      sums[2] += pred == truth, sums[3] += 1;
      sums[4] += truth && pred, sums[5] += truth;
    }
}

PredictorEvaluation evaluate_predictor(const std::vector<PredictorGraph>& graphs, const models::Cggn& net,
                                       const std::vector<double>& markov_probs, int samples, uint64_t seed) {
  const models::CggnConfig& cfg = net.config();
  const int B = cfg.new_nodes;
  SampleOptions so;
  so.new_nodes = B, so.max_nodes = cfg.max_nodes, so.classes = cfg.classes, so.soft_share = 0.0;
  models::Rng rng(seed);
  std::vector<PredictorSample> drawn;
  for (int i = 0; i < samples; ++i) drawn.push_back(draw_sample(graphs, rng, so));

  std::vector<std::array<double, 6>> cggn(drawn.size()), markov(drawn.size());
  models::parallel_for(static_cast<int>(drawn.size()), [&](int i) {
    const PredictorSample& s = drawn[static_cast<size_t>(i)];
    const PredictorGraph& g = graphs[static_cast<size_t>(s.graph)];
    const std::vector<int> observed(s.path.begin(), s.path.begin() + s.observed);
    std::vector<bool> blocked(static_cast<size_t>(g.size()), false);
    for (int r : observed) blocked[static_cast<size_t>(r)] = true;
    const int current = observed.back(), end = s.path.back();
    // the sample's own path is one continuation even when the enumeration stops early
    std::set<std::vector<int>> cut{std::vector<int>(
        s.path.begin() + s.observed, s.path.begin() + s.observed + std::min<int>(B, static_cast<int>(s.path.size()) - s.observed))};
    for (auto& c : simple_paths(g, current, end, blocked, kContinuationLimit, g.size()))
      cut.insert(std::vector<int>(c.begin(), c.begin() + std::min<size_t>(c.size(), static_cast<size_t>(B))));
    std::vector<models::CggnTarget> truths;
    for (const auto& c : cut) truths.push_back(target_of(g, observed, c, B));

    const models::CggnPrediction p = net.predict(s.input);
    GeneratedGraph gen{p.node_probs, {}};
    models::Rng draw_rng(seed * 1000003ull + static_cast<uint64_t>(i));
    std::vector<std::vector<bool>> draws;
    for (int d = 0; d < kEdgeDraws; ++d) draws.push_back(p.sample_edges(draw_rng));
    gen.edges = mode_of(draws);
    double* a = cggn[static_cast<size_t>(i)].data();
    std::fill(a, a + 6, 0.0);
    score_sample(gen, s.observed, truths, a);

    // type-Markov: from the current room's (one-hot) type; a chain of links
    ClassDistribution cur(s.input.features.begin() + (s.observed - 1) * cfg.classes,
                          s.input.features.begin() + s.observed * cfg.classes);
    const MarkovChain chain = type_markov_chain(markov_probs, cur, s.input.destination, B, false);
    GeneratedGraph mk;
    for (const auto& d : chain.nodes) mk.node_probs.emplace_back(d.begin(), d.end());
    models::CggnPrediction chain_pred;
    chain_pred.alpha = {1.0f};
    for (int t = 0; t < B; ++t)
      for (int j = 0; j < s.observed + t; ++j) {
        const bool link = j == s.observed - 1 + t;  // the node before on the chain (current room for t = 0)
        chain_pred.pairs.emplace_back(t, j);
        chain_pred.theta.push_back({link ? static_cast<float>(chain.links[static_cast<size_t>(t)]) : 0.0f});
      }
    draws.clear();
    for (int d = 0; d < kEdgeDraws; ++d) draws.push_back(chain_pred.sample_edges(draw_rng));
    mk.edges = mode_of(draws);
    double* b = markov[static_cast<size_t>(i)].data();
    std::fill(b, b + 6, 0.0);
    score_sample(mk, s.observed, truths, b);
  });
  auto total = [&](const std::vector<std::array<double, 6>>& v) {
    double s[6] = {0, 0, 0, 0, 0, 0};
    for (const auto& a : v)
      for (int k = 0; k < 6; ++k) s[k] += a[static_cast<size_t>(k)];
    const double n = std::max<size_t>(1, v.size());
    return PredictorScores{100.0 * s[0] / n, 100.0 * s[1] / n, s[3] > 0 ? 100.0 * s[2] / s[3] : 0.0,
                           s[5] > 0 ? 100.0 * s[4] / s[5] : 0.0};
  };
  PredictorEvaluation e;
  e.samples = samples, e.nodes = B;
  e.cggn = total(cggn), e.type_markov = total(markov);
  return e;
}

}  // namespace toponav::engine
