#pragma once
/// @file
/// @brief The learned navigator in the agent (viewpoint level): the rows of
/// engine/navigator_features.h made from the step record — the scene graph's rooms and the
/// prediction's imagined rooms as nodes, each candidate's view as u_i, the current room's fused
/// distribution as the STOP row and the current row — scored by models::NavigatorNet; the rule
/// layers (navigator.h apply_rules) act on its logits as on the heuristic's.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/navigator.h"
#include "engine/step_record.h"
#include "models/navigator_net.h"

namespace toponav::engine {

inline constexpr char kNavigatorFile[] = "navigator.tnw";                  //!< the graph variant
inline constexpr char kBaselineNavigatorFile[] = "navigator_baseline.tnw";  //!< the Baseline (no graph)

/// @brief A navigator network with the name traces and metrics.json record.
struct LearnedNavigator {
  std::shared_ptr<const models::NavigatorNet> net;
  std::string name;
};

/// @brief Loads weights whose rows are engine/navigator_features.h's.
/// @throws toponav::Error "<file>: <what>" on a missing, corrupt or mismatched file
LearnedNavigator load_learned_navigator(const std::filesystem::path& file);

/// @brief The recurrent state the agent carries from step to step.
struct LearnedNavigatorState {
  bool started = false;
  models::LSTMState lstm;
  std::vector<float> previous;  //!< previous_row() of the last action
  models::Var logits;           //!< the last step's logits [1, candidates + 1] (STOP last), with their tape
};

/// @brief Sets every candidate's logit and the STOP logit of `rec` (perception, graph, room,
/// prediction and candidates' views set; `visited` and `progress` from score_heuristic, whose
/// logits this replaces — a residual net adds its correction to them, times its gain) and
/// advances `state`.
void score_learned(StepRecord& rec, const NavigatorInput& in, const models::NavigatorNet& net,
                   LearnedNavigatorState& state, int max_steps);

/// @brief After the action: remember what was chosen (the next step's previous-action row).
void remember_action(LearnedNavigatorState& state, const StepRecord& rec);

}  // namespace toponav::engine
