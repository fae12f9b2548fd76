#pragma once
/// @file
/// @brief Hindsight on the imagination: when the agent enters a room, was it of the type that the
/// first imagined node of the step before named? Ground truth (StepTruth) judges it, after the
/// fact — for the debugger and the metrics, never for the agent.
#include <optional>
#include <vector>

#include "engine/step_record.h"

namespace toponav::engine {

/// @brief A room entry after a step that imagined something.
struct RoomEntryCheck {
  int step = 0;          //!< the step at whose viewpoint the agent is in the new room
  int region = -1;       //!< the entered region (ground truth)
  char predicted = 0;    //!< most likely type of the previous step's first imagined node
  char actual = 0;       //!< the entered region's true type
  bool right() const { return predicted == actual; }
};

/// @brief Every room entry in `steps` (the true region differs from the previous step's and is a
/// region) whose previous step imagined at least one node.
std::vector<RoomEntryCheck> room_entry_checks(const std::vector<StepRecord>& steps);

/// @brief The check of step `k` of `steps`, if the agent entered a room there.
std::optional<RoomEntryCheck> room_entry_check(const std::vector<StepRecord>& steps, size_t k);

/// @brief prediction_next_room_accuracy: percent of those entries that were right; nullopt when
/// the episode has none (no G, or no room entered).
std::optional<double> next_room_accuracy(const std::vector<StepRecord>& steps);

}  // namespace toponav::engine
