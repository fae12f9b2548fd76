#pragma once
/// @file
/// @brief Prediction slot: imagined rooms between the agent's room and the goal (up to B = 5),
/// with class distributions and edge probabilities; the subgoal is the first imagined node.
#include <memory>
#include <string>
#include <vector>

#include "engine/ground_truth.h"
#include "engine/perception.h"
#include "engine/scene_graph.h"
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

/// @brief What a predictor sees: the agent's observed room graph, exactly what the paper's
/// predictor consumes — rooms with their fused class distributions, the room edges (the agent
/// walked between them), the current room, and the goal type.
struct PredictionInput {
  const SceneGraph* graph = nullptr;  //!< the agent's scene graph after this step's mapping
  int current_room = -1;              //!< index into graph->rooms
  char goal = 0;                      //!< goal room type (one-letter code)
  /// @brief The fused distribution of the current room.
  const ClassDistribution& current_distribution() const { return graph->rooms[static_cast<size_t>(current_room)].probs; }
};

/// @brief A learned (or stand-in) predictor: the observed room graph in, imagined rooms out.
class Predictor {
 public:
  virtual ~Predictor() = default;
  virtual Prediction predict(const PredictionInput& in) const = 0;
  virtual std::string name() const = 0;
};

/// @brief An oracle predictor (G*): also reads the ground truth, by name.
class OraclePredictor {
 public:
  virtual ~OraclePredictor() = default;
  virtual Prediction predict(const PredictionInput& in, const OracleQuery& q) const = 0;
  virtual std::string name() const = 0;
};

/// @brief The type-Markov chain from the current room's distribution: node k + 1 = Σ_c P(· | c,
/// goal) · node k; links[k] = the probability that the walk had not reached the goal type before
/// node k (node k links to node k − 1, node 0 to the current room). `stop_at_goal` ends the
/// chain once its most likely type is the goal (the agent's predictor); without, it always
/// yields max_nodes nodes (the evaluation's). `probs`: TypeMarkovTable::probabilities().
struct MarkovChain {
  std::vector<ClassDistribution> nodes;
  std::vector<double> links;
};
MarkovChain type_markov_chain(const std::vector<double>& probs, ClassDistribution cur, int goal, int max_nodes,
                              bool stop_at_goal);

/// @brief G*: the true rooms on the shortest path ahead, one-hot, edges of probability 1.
std::unique_ptr<OraclePredictor> make_oracle_predictor();
/// @brief G stand-in: chains P(next | current, goal) from the table, stopping at the goal type.
/// @param table_file where the table came from, named in the predictor's name (its slot in
/// metrics.json); empty for the shipped table (resources/type_markov.json)
std::unique_ptr<Predictor> make_type_markov_predictor(TypeMarkovTable table, const std::string& table_file = "");

}  // namespace toponav::engine
