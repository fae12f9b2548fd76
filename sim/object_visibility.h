#pragma once
/// @file
/// @brief Which objects each viewpoint sees: the first surface on the ray from the camera to the
/// object's box centre belongs to the object, within a range. Shared by the simulator (visible
/// object candidates) and the metrics (object-goal success).
#include <vector>

#include "sim/building.h"

namespace toponav::sim {

inline constexpr double kObjectRange = 5.0;  //!< m, farthest visible object

/// @brief Per viewpoint, the ids of the objects it sees (sorted). Empty lists without a mesh.
std::vector<std::vector<int>> visible_objects(const Building& b, double range = kObjectRange);

/// @brief Viewpoints (indices) from which object `object_id` is visible.
std::vector<int> viewpoints_seeing(const std::vector<std::vector<int>>& visible, int object_id);

}  // namespace toponav::sim
