#pragma once
/// @file
/// @brief How well an agent's room level matches the building: rooms created vs rooms truly
/// visited, room purity, and the accuracy of the fused room type (issue 6, "Mapping").
#include "engine/scene_graph.h"
#include "sim/building.h"

namespace toponav::engine {

/// @brief Means over episodes (counts) and pooled rates in percent.
struct MappingMetrics {
  int episodes = 0;
  double rooms_created = 0.0;   //!< room nodes per episode
  double rooms_visited = 0.0;   //!< distinct true regions among the cameras per episode
  double purity = 0.0;          //!< % of cameras in the majority true region of their room node
  double completeness = 0.0;    //!< % of cameras in the room node holding most of their true region
  double room_type_accuracy = 0.0;    //!< % of room nodes whose fused argmax is their majority region's type
  double fused_camera_accuracy = 0.0; //!< % of cameras whose room node's fused argmax is their true type
  double camera_accuracy = 0.0;       //!< % of cameras whose own argmax is their true type (no fusion)
};

/// @brief Accumulates final scene graphs of episodes.
class MappingTally {
 public:
  void add(const SceneGraph& g, const sim::NavGraph& nav);
  MappingMetrics result() const;

 private:
  int episodes_ = 0;
  long rooms_ = 0, visited_ = 0, cameras_ = 0, pure_ = 0, complete_ = 0;
  long room_type_ok_ = 0, fused_ok_ = 0, camera_ok_ = 0;
};

}  // namespace toponav::engine
