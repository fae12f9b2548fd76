#pragma once
/// @file
/// @brief The header every frame carries: instruction, goal, agent spec, step k/N, outcome so far.
#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

/// @brief "outcome so far" of a step from its ground truth: where the agent is, how far the goal
/// is, and, at a STOP or the last step, success or failure (what the final outcome will say).
std::string outcome_so_far(const EpisodeView& view);

void draw_header_panel(const EpisodeView& view, const PanelRect& panel);

}  // namespace toponav::ui
