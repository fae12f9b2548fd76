#pragma once
/// @file
/// @brief A trace drawn over its building's top-down map, every floor side by side (`toponav map
/// BUILDING --trace FILE`): the agent's path, the episode's shortest path, the goal rooms, start
/// and stop, and each hop between floors marked at both ends.
#include <opencv2/core.hpp>

#include "engine/trace.h"
#include "sim/building.h"
#include "ui/top_down_map.h"

namespace toponav::ui {

/// @brief The map image (8-bit BGR) with the trace drawn over it and a legend line below.
/// @throws std::invalid_argument naming the first trace viewpoint the building does not have
cv::Mat draw_trace_map(const sim::Building& building, const engine::Trace& trace, const TopDownMapConfig& config = {});

}  // namespace toponav::ui
