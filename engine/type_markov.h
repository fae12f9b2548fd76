#pragma once
/// @file
/// @brief The type-Markov predictor's table P(next room type | current type, goal type): the
/// labelled stand-in for the learned graph predictor (G). Counted once from the default train
/// layouts (`toponav train markov`), shipped in resources/type_markov.json.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/building.h"

namespace toponav::engine {

struct TypeMarkovTable {
  /// counts[current][goal][next], code indices (sim::kRegionCodes order)
  std::vector<double> counts = std::vector<double>(30 * 30 * 30, 0.0);
  int buildings = 0;
  std::string source;

  double& at(int cur, int goal, int next) { return counts[(cur * 30 + goal) * 30 + next]; }
  double at(int cur, int goal, int next) const { return counts[(cur * 30 + goal) * 30 + next]; }
  /// @brief All of P(next | cur, goal), same layout as counts, with add-α smoothing over the
  /// types seen anywhere in the table (rows without counts become that smoothed prior).
  std::vector<double> probabilities(double alpha = 0.1) const;

  /// @brief Adds one building: for every room and every other type present, the type of the next
  /// room on the room-graph shortest paths towards the nearest room of that type (ties split).
  void add(const sim::NavGraph& nav);
  /// @brief The same for a room graph given as a class index per room and ascending adjacency.
  void add(const std::vector<int>& type, const std::vector<std::vector<int>>& adjacent);
};

void save_type_markov(const TypeMarkovTable& t, const std::filesystem::path& file);
/// @throws sim::Error naming the file on a malformed or mismatched table
TypeMarkovTable load_type_markov(const std::filesystem::path& file);

}  // namespace toponav::engine
