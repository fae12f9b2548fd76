#pragma once
/// @file
/// @brief What the timeline marks on each step of a trace: where the agent parted from the
/// teacher, where mapping went wrong (a wrong merge or a split made at that step, against the
/// trace's ground truth), where a rule's mask forced the choice, and the two curves the strip
/// chart draws. A pure function of the records.
#include <vector>

#include "engine/step_record.h"

namespace toponav::engine {

struct StepMarks {
  bool parted = false;       //!< the chosen action is not the teacher's (shortest-path action)
  bool wrong_merge = false;  //!< this step joined its new camera into a room of another true region
  bool split = false;        //!< this step opened a second room node for a true region
  bool mask_forced = false;  //!< a masked action had a higher logit than the one chosen
  double p_stop = 0.0;       //!< the STOP probability the navigator gave
  double p_goal_room = 0.0;  //!< probability that the current room node is of the goal type (0 without one)
};

/// @brief One entry per step; `goal` is the episode's goal room code.
std::vector<StepMarks> step_marks(const std::vector<StepRecord>& steps, char goal);

}  // namespace toponav::engine
