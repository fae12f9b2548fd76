#pragma once
/// @file
/// @brief Scene graph panel: building → rooms → cameras in three rows; rooms coloured by their
/// most likely type with its probability; the prediction's imagined rooms dashed with their top-3
/// classes and edge probabilities; the current room and camera highlighted; hover for details.
#include <vector>

#include "engine/step_record.h"
#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

/// @brief Where each node of a step's graph is drawn.
struct SceneGraphLayout {
  ImVec2 building;
  std::vector<ImVec2> rooms;     //!< per RoomNode, in id order
  std::vector<ImVec2> cameras;   //!< per CameraNode, in id order
  std::vector<ImVec2> imagined;  //!< per imagined node of the prediction
  float room_radius = 14.0f;     //!< px
  float camera_radius = 4.0f;    //!< px
  float rooms_y = 0, imagined_y = 0, cameras_y = 0;  //!< px, the rows' centre lines
};

/// @brief Lays out the graph of `r` in `panel`: rooms spread evenly over their row, imagined
/// rooms over the next, each camera under its room.
SceneGraphLayout scene_graph_layout(const engine::StepRecord& r, const PanelRect& panel);

/// @brief Draws the panel.
void draw_scene_graph_panel(const EpisodeView& view, const UiState& ui, const PanelRect& panel);

}  // namespace toponav::ui
