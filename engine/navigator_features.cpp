#include "engine/navigator_features.h"

#include <algorithm>

#include "sim/region_codes.h"

namespace toponav::engine {
namespace {

static_assert(kNavClasses == sim::kNumRegionCodes);

void append_probs(std::vector<float>& out, const ClassDistribution& p) {
  for (int k = 0; k < kNavClasses; ++k)
    out.push_back(static_cast<size_t>(k) < p.size() ? static_cast<float>(p[static_cast<size_t>(k)]) : 0.0f);
}

float visits_feature(int visits) { return static_cast<float>(std::min(visits, 3)) / 3.0f; }

}  // namespace

models::NavigatorConfig navigator_config(bool graph) {
  models::NavigatorConfig c;
  c.classes = kNavClasses;
  c.node_dim = kNavNodeDim;
  c.candidate_dim = kNavCandidateDim;
  c.current_dim = kNavCurrentDim;
  c.previous_dim = kNavPreviousDim;
  c.graph = graph;
  return c;
}

void NavigatorRows::add_node(const ClassDistribution& probs, bool current, int visits, bool imagined, double link) {
  append_probs(nodes_, probs);
  nodes_.push_back(current ? 1.0f : 0.0f);
  nodes_.push_back(visits_feature(visits));
  nodes_.push_back(imagined ? 1.0f : 0.0f);
  nodes_.push_back(static_cast<float>(link));
}

void NavigatorRows::add_candidate(const ClassDistribution& probs, int visits, bool stop, double distance_m, double progress) {
  append_probs(candidates_, probs);
  candidates_.push_back(static_cast<float>(probs[static_cast<size_t>(goal_)]));
  double match = 0.0;
  for (size_t k = 0; k < subgoal_.size() && k < probs.size(); ++k) match += subgoal_[k] * probs[k];
  candidates_.push_back(static_cast<float>(match));
  candidates_.push_back(visits > 0 ? 1.0f : 0.0f);
  candidates_.push_back(visits_feature(visits));
  candidates_.push_back(stop ? 1.0f : 0.0f);
  candidates_.push_back(static_cast<float>(std::min(distance_m / 5.0, 2.0)));
  candidates_.push_back(static_cast<float>(progress));
}

models::NavigatorStep NavigatorRows::finish(const ClassDistribution& current, int step, int max_steps,
                                            const std::vector<float>& previous) const {
  models::NavigatorStep s;
  s.destination = goal_;
  const int n = static_cast<int>(nodes_.size()) / kNavNodeDim;
  s.nodes = n > 0 ? models::Tensor::from({n, kNavNodeDim}, nodes_) : models::Tensor({0, kNavNodeDim});
  s.candidates = models::Tensor::from({static_cast<int>(candidates_.size()) / kNavCandidateDim, kNavCandidateDim}, candidates_);
  append_probs(s.current, current);
  append_probs(s.current, subgoal_);
  s.current.push_back(static_cast<float>(current[static_cast<size_t>(goal_)]));
  s.current.push_back(max_steps > 0 ? static_cast<float>(step) / static_cast<float>(max_steps) : 0.0f);
  s.previous = previous;
  return s;
}

std::vector<float> previous_row(const ClassDistribution* chosen, bool moved) {
  std::vector<float> r;
  if (chosen) append_probs(r, *chosen);
  else r.assign(kNavClasses, 0.0f);
  r.push_back(moved ? 1.0f : 0.0f);
  return r;
}

}  // namespace toponav::engine
