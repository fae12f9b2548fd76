#pragma once
/// @file
/// @brief The agent's three-level scene graph: building → rooms → cameras. Intra-level edges are
/// traversability (rooms the agent walked between; hops between cameras), inter-level edges are
/// composition (a room's cameras). A plain value type: copied with the agent, stored in traces.
#include <string>
#include <utility>
#include <vector>

#include "engine/perception.h"

namespace toponav::engine {

struct CameraNode {
  int id = 0;
  int viewpoint = -1;             //!< index in the building's NavGraph
  std::string viewpoint_id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  //!< m
  ClassDistribution probs;        //!< room-type distribution of its panorama
  int room = -1;                  //!< room node it belongs to
  int step = 0;                   //!< step at which it was added
};

struct RoomNode {
  int id = 0;
  std::vector<int> cameras;       //!< composition edges
  ClassDistribution log_probs;    //!< Σ log of member distributions (unnormalised)
  ClassDistribution probs;        //!< normalised product of member distributions
};

struct SceneGraph {
  std::string building;           //!< the top level
  std::vector<RoomNode> rooms;
  std::vector<CameraNode> cameras;
  std::vector<std::pair<int, int>> room_edges;    //!< (a, b), a < b
  std::vector<std::pair<int, int>> camera_edges;  //!< (a, b), a < b: hops taken

  /// @brief Camera node at viewpoint `vp`, or -1.
  int camera_at(int vp) const;
  /// @brief Adds a camera; joins room `room`, or a new room when room < 0. Returns its id.
  int add_camera(int vp, const std::string& vp_id, const Eigen::Vector3d& pos, ClassDistribution probs,
                 int room, int step);
  /// @brief Records a hop between two cameras (and between their rooms when they differ).
  void connect(int camera_a, int camera_b);
};

}  // namespace toponav::engine
