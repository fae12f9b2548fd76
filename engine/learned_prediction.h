#pragma once
/// @file
/// @brief G, learned: the CGGN (models/cggn.h) on the agent's observed room graph.
///
/// The scene graph's rooms in creation order become the observed nodes (at most the network's
/// max_nodes: beyond that, the rooms fewest hops from the current one are kept, in creation
/// order), their fused distributions the node features, the walked room edges the adjacency,
/// the goal type the destination. The B generated rooms are the imagined nodes, cut after the
/// first whose most likely type is the goal; edge_probs are the mixture's marginal edge
/// probabilities Σ_k α_k θ_k over [current room, node 0, ...]. In a room whose most likely type
/// already is the goal nothing is imagined (as the type-Markov stand-in).
#include <filesystem>
#include <memory>
#include <string>

#include "engine/prediction.h"
#include "models/cggn.h"

namespace toponav::engine {

inline constexpr char kPredictorFile[] = "predictor.tnw";

/// @brief The CGGN as the agent's predictor; `label` names the weights in its name().
std::shared_ptr<const Predictor> make_cggn_predictor(std::shared_ptr<const models::Cggn> net, std::string label);
/// @brief Loads weights; the name records the file's name and checksum.
/// @throws toponav::Error "<file>: <what>" on a missing, corrupt or mismatched file
std::shared_ptr<const Predictor> load_cggn_predictor(const std::filesystem::path& file);

/// @brief Throws toponav::Error("<file>: ...") unless `net` predicts the sim::kRegionCodes classes.
void check_predictor_classes(const models::Cggn& net, const std::filesystem::path& file);

/// @brief The network's input for an observed room graph (see the file comment).
/// @return the input and, per observed node, its room index in the scene graph
std::pair<models::CggnGraph, std::vector<int>> cggn_input(const PredictionInput& in, const models::CggnConfig& c);

}  // namespace toponav::engine
