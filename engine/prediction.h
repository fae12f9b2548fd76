#pragma once
/// @file
/// @brief Prediction slot: imagined rooms between the agent's room and the goal (up to B = 5),
/// with class distributions and edge probabilities; the subgoal is the first imagined node.
#include <memory>
#include <string>
#include <vector>

#include "engine/perception.h"
#include "engine/type_markov.h"

namespace toponav::engine {

inline constexpr int kMaxImagined = 5;  //!< B of the paper

struct ImaginedNode {
  ClassDistribution probs;
  int true_region = -1;  //!< G* only: the region it stands for (ground truth, for debugging)
};

struct Prediction {
  std::vector<ImaginedNode> nodes;
  /// edge_probs[i][j], j < i, over [current room, node 0, node 1, ...] (lower triangular)
  std::vector<std::vector<double>> edge_probs;
  std::string source;  //!< implementation name
  bool empty() const { return nodes.empty(); }
  /// @brief The subgoal: the first imagined node's distribution (empty when none).
  ClassDistribution subgoal() const { return nodes.empty() ? ClassDistribution{} : nodes.front().probs; }
};

/// @brief What a predictor sees.
struct PredictionInput {
  ClassDistribution current_room;  //!< fused distribution of the agent's room
  char goal = 0;
  // ground truth, used only by the oracle
  const sim::Building* building = nullptr;
  int viewpoint = -1;
  const std::vector<int>* goal_next_hop = nullptr;  //!< next hop towards the nearest goal viewpoint
};

class Predictor {
 public:
  virtual ~Predictor() = default;
  virtual Prediction predict(const PredictionInput& in) const = 0;
  virtual std::string name() const = 0;
};

/// @brief G*: the true rooms on the shortest path ahead, one-hot, edges of probability 1.
std::unique_ptr<Predictor> make_oracle_predictor();
/// @brief G stand-in: chains P(next | current, goal) from the table, stopping at the goal type.
std::unique_ptr<Predictor> make_type_markov_predictor(TypeMarkovTable table);

}  // namespace toponav::engine
