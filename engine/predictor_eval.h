#pragma once
/// @file
/// @brief The paper's evaluation of a graph predictor (Prediction, "Graph prediction result"),
/// the CGGN and the type-Markov stand-in on the same samples.
///
/// A sample as in training (engine/predictor_data.h) with one-hot observed rooms. Its ground
/// truths are every continuation: each simple path from the current room to the end room that
/// avoids the observed rooms (at most kContinuationLimit), cut to its first B rooms. Nodes: a
/// continuation's score is the share of its rooms whose type is the predicted top-1 (top-5) of
/// the generated node at the same position; the sample scores the best continuation;
/// node_top1/top5 average samples. Edges: 100 draws from the predicted edge distribution, their
/// mode (the most frequent draw) is compared with the links of the continuation chosen by the
/// top-1 evaluation, over that continuation's rows (new node t with every earlier node);
/// edge_accuracy = agreeing entries / entries, edge_recall = predicted true links / true links,
/// both pooled over samples. The type-Markov chain (prediction.h, always B nodes) predicts node
/// types from the current room's type and the goal; its edges link each node to the one before
/// with the chain's probability. All percentages.
#include <cstdint>
#include <vector>

#include "engine/predictor_data.h"
#include "models/cggn.h"

namespace toponav::engine {

inline constexpr int kContinuationLimit = 1000;
inline constexpr int kEdgeDraws = 100;

struct PredictorScores {
  double node_top1 = 0, node_top5 = 0, edge_accuracy = 0, edge_recall = 0;
};

struct PredictorEvaluation {
  int samples = 0;
  int nodes = 0;  //!< B
  PredictorScores cggn, type_markov;
};

/// @brief Scores `net` and the type-Markov chain of `markov_probs` (TypeMarkovTable::probabilities())
/// on `samples` samples drawn from `graphs` with `seed`. Deterministic for any thread count.
PredictorEvaluation evaluate_predictor(const std::vector<PredictorGraph>& graphs, const models::Cggn& net,
                                       const std::vector<double>& markov_probs, int samples, uint64_t seed);

/// @brief One predictor's output on a sample, as the evaluation scores it.
struct GeneratedGraph {
  std::vector<std::vector<float>> node_probs;  //!< B × classes
  std::vector<bool> edges;                     //!< the mode of the draws, CggnPrediction::pairs order
};

/// @brief Scores of one sample's generated graph against its continuations (targets), added to
/// running sums: [top1, top5, edges agreeing, edge entries, true links found, true links].
void score_sample(const GeneratedGraph& g, int observed, const std::vector<models::CggnTarget>& truths,
                  double sums[6]);

}  // namespace toponav::engine
