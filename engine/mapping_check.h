#pragma once
/// @file
/// @brief The agent's room level against the truth a trace records, step by step: each camera's
/// true region, cameras joined into a room of another true region (wrong merges), and true rooms
/// split over several room nodes. Debugging only — ground truth the agent never sees; the panels
/// and `export` draw it, the timeline marks the steps where it changes.
#include <vector>

#include "engine/step_record.h"

namespace toponav::engine {

struct MappingCheck {
  std::vector<int> camera_region;      //!< per camera of the step's graph: true region (-1 unknown)
  std::vector<int> room_region;        //!< per room node: the true region most of its cameras are in (-1 none)
  std::vector<bool> camera_misjoined;  //!< the camera's true region is not its room node's majority region
  std::vector<bool> room_merged;       //!< the room node holds cameras of two or more true regions
  std::vector<bool> room_split;        //!< its majority region is also the majority region of another room node
  int merges() const;                  //!< room nodes merged
  int splits() const;                  //!< room nodes split (counted per node)
};

/// @brief The check of the graph at `steps[step]`: a camera's true region is the truth of the step
/// that stood at its viewpoint (the one that added it), -1 when no step did. Ties for the
/// majority go to the region seen first.
MappingCheck check_mapping(const std::vector<StepRecord>& steps, size_t step);

/// @brief Whether step `step` joined its new camera into a room node of another true region (a
/// wrong merge made at that step) — false for steps that added no camera.
bool wrong_merge_at(const std::vector<StepRecord>& steps, size_t step);
/// @brief Whether step `step` opened a new room node for a camera whose true region already had
/// one (a split made at that step).
bool split_at(const std::vector<StepRecord>& steps, size_t step);

}  // namespace toponav::engine
