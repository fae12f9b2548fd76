#pragma once
/// @file
/// @brief The conditional graph generation network (CGGN) of the paper's Prediction stage: given
/// the observed room graph (adjacency, room-class probabilities), the current room and the
/// destination class, it generates B new rooms — a trajectory towards the destination — with
/// class distributions and a mixture-of-Bernoulli distribution over their edges (GRAN-style).
///
/// Nodes: the n observed rooms, then B new ones. h⁰ of an observed room i is
/// W [L_i, x_i, d, c_i] + b — L_i its row of the lower-triangular adjacency (width max_nodes),
/// x_i its class probabilities, d the destination one-hot, c_i = 1 for the current room (the
/// paper's training prefix always ends in the current room; an agent's scene graph need not, so
/// the network is told) — and zeros for the new nodes. Message edges: the observed room edges and
/// every pair that involves a new node, both directions, each with the paper's 4-d feature
/// [src existing, src new, dst existing, dst new] followed by GRAN's position of each new end
/// (one-hot over B for src, then for dst; zeros for an existing end). Without the positions the
/// B zero-initialised, identically connected new nodes would stay identical through every round
/// (by symmetry), so every new node would get the same class distribution. R rounds of GRAN message passing, each with
/// its own weights: m = MLP_f([h_s − h_d, e]) ⊙ σ(MLP_g([h_s − h_d, e])), summed at d, GRU
/// update. Outputs: class logits MLP_x(h_t) (3 layers) for each new node t; for each new row
/// pair (t, j), j < t, θ_k = σ(MLP_θ(h_t − h_j)) and per graph α = softmax(Σ MLP_α(h_t − h_j))
/// over all B rows.
#include <filesystem>
#include <utility>
#include <vector>

#include "models/autograd.h"
#include "models/init.h"
#include "models/layers.h"

namespace toponav::models {

/// @brief Architecture (stored in the weight file as config.*).
struct CggnConfig {
  int classes = 30;      //!< room classes (sim::kRegionCodes order)
  int max_nodes = 40;    //!< width of the adjacency row L_i: observed rooms the network can take
  int new_nodes = 5;     //!< B
  int hidden = 64;       //!< node state size (the paper: 256; docs/prediction.md measures why 64)
  int layers = 5;        //!< R rounds of message passing
  int mixtures = 20;     //!< K Bernoulli components
  int node_hidden = 128; //!< hidden width of the 3-layer class MLP
  int input_dim() const { return max_nodes + 2 * classes + 1; }
};

/// @brief One generation problem: the observed room graph and the destination.
struct CggnGraph {
  int observed = 0;                          //!< n ≥ 1 (≤ max_nodes)
  std::vector<std::pair<int, int>> edges;    //!< observed room edges, node indices < observed, i ≠ j
  std::vector<float> features;               //!< observed × classes, class probabilities per room
  int current = 0;                           //!< the room the agent is in (< observed)
  int destination = 0;                       //!< destination class
};

/// @brief What should have been generated: the valid new nodes, at most B.
struct CggnTarget {
  std::vector<int> classes;                  //!< class of new node t (t < B)
  /// links[t]: the earlier nodes new node t connects to — observed rooms 0..n−1, new node u as n + u
  std::vector<std::vector<int>> links;
};

/// @brief One graph's generated distribution.
struct CggnPrediction {
  int observed = 0;
  std::vector<std::vector<float>> node_probs;  //!< B × classes
  std::vector<float> alpha;                    //!< K mixture weights
  /// pairs (t, j): new node t (0..B−1) with earlier node j (observed 0..n−1, new u as n + u),
  /// row-major over t then j; theta[p][k]
  std::vector<std::pair<int, int>> pairs;
  std::vector<std::vector<float>> theta;
  /// Σ_k α_k θ_k of pair p.
  float edge_probability(size_t p) const;
  /// One draw: a mixture component from α, then each pair's edge from its θ. Same order as pairs.
  std::vector<bool> sample_edges(Rng& rng) const;
};

/// @brief Forward results of a batch (tape kept for backward when trained).
struct CggnBatchOutput {
  Var node_logits;     //!< [G·B, classes]
  Var edge_logits;     //!< [P, K] over all graphs' new-row pairs, graph by graph
  Var mixture_logits;  //!< [G, K]
  std::vector<int> pair_offset;  //!< G + 1: graph g's pairs are [pair_offset[g], pair_offset[g + 1])
};

class Cggn {
 public:
  Cggn(CggnConfig config, Rng& rng);
  /// @throws models::Error "<path>: <what>" on a missing, corrupt or mismatched file
  static Cggn load(const std::filesystem::path& path);
  void save(const std::filesystem::path& path) const;

  const CggnConfig& config() const { return config_; }
  /// Runs the network on a batch (each graph's observed ≤ max_nodes, features sized).
  CggnBatchOutput forward(const std::vector<const CggnGraph*>& graphs) const;
  /// Node cross-entropy over the valid new nodes (mean) + mixture-of-Bernoulli NLL over each
  /// graph's valid new rows (mean over graphs); `node_loss`/`edge_loss` receive the two parts.
  Var loss(const CggnBatchOutput& out, const std::vector<const CggnGraph*>& graphs,
           const std::vector<const CggnTarget*>& targets, float* node_loss = nullptr, float* edge_loss = nullptr) const;
  /// Inference on one graph (without a tape: infer()).
  CggnPrediction predict(const CggnGraph& graph) const;
  /// The raw outputs of one graph, computed on plain matrices (no tape): the same function as
  /// forward({&graph}) — node logits [B, classes], edge logits [pairs, K], mixture logits [1, K].
  struct Logits {
    Matrix nodes, edges, mixture;
  };
  Logits infer(const CggnGraph& graph) const;

  NamedParams trainable() const;
  /// Everything the weight file holds (config first).
  NamedParams all_params() const;

 private:
  struct Round {
    MLP message, gate;
    GRUCell update;
  };
  CggnConfig config_;
  Linear embed_;
  std::vector<Round> rounds_;
  MLP node_head_, theta_head_, alpha_head_;
};

/// Throws models::Error("<where>", ...) when a graph cannot be fed to a network of this config.
void check_graph(const CggnGraph& g, const CggnConfig& c, const std::string& where);

}  // namespace toponav::models
