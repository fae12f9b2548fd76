#pragma once
/// @file
/// @brief The graph predictor's data: room connectivity graphs of building folders (DESIGN's
/// room-graph rule, generated or graph-only imported buildings alike) and the paper's samples —
/// a start and an end room, one simple path between them, a prefix of it observed, the next
/// (at most B) rooms of the path the target.
///
/// Observation: the prefix's rooms in path order, the edges between consecutive ones (what
/// walking the prefix observes), the current room = the last of the prefix, the end room's
/// type as destination. Target: the path's next rooms; new node t links to every earlier node
/// (observed or new) that it is adjacent to in the building's room graph (always to the one
/// before it on the path).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "models/cggn.h"
#include "models/init.h"
#include "sim/room_graph.h"

namespace toponav::engine {

/// @brief A room graph as the predictor sees it: room types as class indices and adjacency.
struct PredictorGraph {
  std::string building;
  std::vector<int> type;                 //!< class index (sim::kRegionCodes order) per room
  std::vector<std::vector<int>> adjacent;  //!< ascending
  int size() const { return static_cast<int>(type.size()); }
  bool linked(int a, int b) const;
};

PredictorGraph predictor_graph(const sim::RoomGraph& g, std::string building);
/// @brief The room graphs of every building folder under `dir` (graphs without an edge skipped).
/// @throws toponav::Error naming the folder when none has a usable room graph
std::vector<PredictorGraph> load_predictor_graphs(const std::filesystem::path& dir);

/// @brief Every simple path from `from` to `to` that avoids `blocked` rooms, each as the rooms
/// after `from` up to and including `to`, at most `limit` of them and at most `max_rooms` rooms
/// long (depth first; neighbours in a random order when `rng` is given, so a capped list is a
/// random subset, else ascending). `from` itself is never revisited.
std::vector<std::vector<int>> simple_paths(const PredictorGraph& g, int from, int to, const std::vector<bool>& blocked,
                                           int limit, int max_rooms, models::Rng* rng = nullptr);

struct SampleOptions {
  int new_nodes = 5;        //!< B
  int max_nodes = 40;       //!< most observed rooms (the network's adjacency width)
  int classes = 30;
  int path_limit = 500;     //!< simple paths enumerated per (start, end) before one is drawn
  double soft_share = 0.5;  //!< share of samples whose observed rooms carry noisy distributions
  /// share of samples whose path is a shortest one (each step to a random neighbour one hop
  /// closer to the end) instead of a uniform simple path
  double shortest_share = 0.0;
  /// share of samples that go, on a shortest path, to the room of the drawn end room's type
  /// nearest the start (what an agent told "go to the kitchen" needs) instead of the end room itself
  double nearest_share = 0.0;
};

/// @brief One training or evaluation sample.
struct PredictorSample {
  int graph = 0;
  std::vector<int> path;   //!< rooms start..end
  int observed = 0;        //!< path[0, observed) is the observation
  models::CggnGraph input;
  models::CggnTarget target;
};

/// @brief Draws a sample: a graph uniformly, start ≠ end uniformly among rooms connected to each
/// other, a path uniformly among the (capped) simple paths, an observed prefix of 1 .. len − 1
/// rooms (≤ max_nodes). With probability soft_share every observed room's one-hot type becomes a
/// noisy distribution softmax(κ·onehot + N(0, 1)) with κ uniform in [1, 5] (what a fused learned
/// perception looks like, sometimes wrong); otherwise one-hot, as the paper.
PredictorSample draw_sample(const std::vector<PredictorGraph>& graphs, models::Rng& rng, const SampleOptions& o);

/// @brief Target of a continuation `next` (rooms after the current one) of a sample's
/// observation: classes and links of its first B rooms.
models::CggnTarget target_of(const PredictorGraph& g, const std::vector<int>& observed_rooms,
                             const std::vector<int>& next, int new_nodes);

}  // namespace toponav::engine
