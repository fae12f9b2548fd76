#pragma once
/// @file
/// @brief The navigator of the paper's Area-Goal task (supplementary): an LSTM whose initial
/// hidden and cell states come from the destination, which at every step attends over the
/// encoded scene graph (observed and imagined nodes), reads the current view and the previous
/// action, and scores every candidate as W5 (W3 h ⊙ W4 u_i) (the residual variant adds a rule's
/// scores times a learned gain). STOP is scored like a candidate:
/// the caller passes it as the last candidate row (its features say so).
///
/// Per step: node states S = LN(E + MHA(E, E)), E = ReLU(W_n nodes) (the small self-attention
/// graph encoder); g = attention of W_q h_{t−1} over S (zeros when the variant sees no graph —
/// the paper's Baseline — or there are no nodes); (h_t, c_t) = LSTM([g, current, previous],
/// (h_{t−1}, c_{t−1})); logits_i = W5 ((W3 h_t) ⊙ ReLU(W4 u_i)). (h_0, c_0) = 3-layer MLPs of
/// the destination one-hot. The engine makes the rows (engine/navigator_features.h).
#include <filesystem>
#include <vector>

#include "models/autograd.h"
#include "models/init.h"
#include "models/layers.h"

namespace toponav::models {

/// @brief Architecture (stored in the weight file).
struct NavigatorConfig {
  int classes = 30;        //!< destination classes (the one-hot's width)
  int node_dim = 0;        //!< width of a graph node row
  int candidate_dim = 0;   //!< width of a candidate row u_i
  int current_dim = 0;     //!< width of the current-view row
  int previous_dim = 0;    //!< width of the previous-action row
  int hidden = 256;        //!< LSTM state and the initial-state MLPs' hidden width
  int model_dim = 64;      //!< node states, attention and the candidate product
  int heads = 2;
  bool graph = true;       //!< false: the Baseline, which sees no graph
  /// Residual: logits_i = a · prior_i + W5 (...), the net correcting a rule's scores
  /// (NavigatorStep::prior, e.g. the heuristic's) with a learned gain a (starts at 1) and W5
  /// starting at zero, so an untrained net scores exactly as the rule.
  bool residual = false;
};

/// @brief What the navigator sees at one step.
struct NavigatorStep {
  int destination = 0;            //!< class index < classes
  Tensor nodes;                   //!< [N, node_dim], N ≥ 0 (unused without graph)
  Tensor candidates;              //!< [C, candidate_dim], C ≥ 1 (STOP is a row)
  std::vector<float> current;     //!< [current_dim]
  std::vector<float> previous;    //!< [previous_dim]
  std::vector<float> prior;       //!< [C] the scores a residual net corrects (empty otherwise)
};

class NavigatorNet {
 public:
  NavigatorNet(NavigatorConfig config, Rng& rng);
  /// @throws models::Error "<path>: <what>" on a missing, corrupt or mismatched file
  static NavigatorNet load(const std::filesystem::path& path);
  void save(const std::filesystem::path& path) const;
  const NavigatorConfig& config() const { return config_; }

  /// (h_0, c_0) of an episode towards `destination`.
  LSTMState initial(int destination) const;
  /// Candidate logits [1, C] of one step; advances `state`. @throws Error on mismatched rows or
  /// a non-finite value.
  Var step(const NavigatorStep& in, LSTMState& state) const;

  NamedParams trainable() const;
  NamedParams all_params() const;

 private:
  NavigatorConfig config_;
  MLP init_h_, init_c_;
  Linear node_embed_;
  MultiHeadAttention encoder_;
  LayerNorm encoder_norm_;
  Linear query_;
  LSTMCell lstm_;
  Linear w3_, w4_, w5_;
  Var prior_gain_;  //!< [1, 1] a of the residual variant
  Var meta_;
};

/// Mean cross-entropy of each step's logits [1, C_t] against its teacher index.
Var episode_loss(const std::vector<Var>& logits, const std::vector<int>& teacher);

}  // namespace toponav::models
