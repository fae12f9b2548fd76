#pragma once
/// @file
/// @brief The rows the learned navigator reads (models/navigator_net.h), made from what the
/// agent perceived — the same rows at room level and at viewpoint level, so one network type
/// serves both. Every row is distributions over the sim::kRegionCodes classes plus a few flags:
///
/// - node (observed room or imagined room): [probs, is current room, min(visits, 3) / 3,
///   imagined, link] — visits: times entered at room level, the room's camera count at
///   viewpoint level; — link: for an imagined node the predictor's probability of its edge to the
///   node before it, 1 for observed rooms;
/// - candidate u_i: [probs, p(goal), Σ_k subgoal_k probs_k, visited, min(visits, 3) / 3, is STOP,
///   min(distance / 5 m, 2), map progress] — STOP is the last row, described by the current
///   room's distribution (distance 0); map progress is the heuristic's observed-map term
///   (docs/engine.md: towards the nearest known room of the goal's or subgoal's type; 0 at room
///   level, where a candidate is one hop);
/// - current: [current room probs, subgoal (zeros without G), p(goal | current room),
///   step / max steps];
/// - previous action: [the chosen candidate's probs, 1 if it was a move].
#include <vector>

#include "engine/perception.h"
#include "models/navigator_net.h"

namespace toponav::engine {

inline constexpr int kNavClasses = 30;  //!< sim::kNumRegionCodes
inline constexpr int kNavNodeDim = kNavClasses + 4;
inline constexpr int kNavCandidateDim = kNavClasses + 7;
inline constexpr int kNavCurrentDim = 2 * kNavClasses + 2;
inline constexpr int kNavPreviousDim = kNavClasses + 1;

/// @brief The architecture the rows fit; `graph` = false for the Baseline.
models::NavigatorConfig navigator_config(bool graph);

/// @brief Builds one step's rows.
class NavigatorRows {
 public:
  NavigatorRows(int goal, const ClassDistribution& subgoal) : goal_(goal), subgoal_(subgoal) {}
  void add_node(const ClassDistribution& probs, bool current, int visits, bool imagined, double link);
  void add_candidate(const ClassDistribution& probs, int visits, bool stop, double distance_m = 0.0, double progress = 0.0);
  /// @brief The step's input; `previous` from previous_row().
  models::NavigatorStep finish(const ClassDistribution& current, int step, int max_steps,
                               const std::vector<float>& previous) const;

 private:
  int goal_;
  ClassDistribution subgoal_;
  std::vector<float> nodes_, candidates_;
};

/// @brief The previous-action row: zeros before the first action.
std::vector<float> previous_row(const ClassDistribution* chosen, bool moved);

}  // namespace toponav::engine
