#pragma once
/// @file
/// @brief The room graph of a building, built from its navigation graph by DESIGN.md's rule.
#include <optional>
#include <utility>
#include <vector>

#include "sim/building.h"

namespace toponav::sim {

/// @brief A room-graph node: one region that has at least one labelled viewpoint.
struct RoomNode {
  int region_index = 0;  //!< region_index as written in vp2room_label.json (≥ 0)
  char code = 0;         //!< MP3D one-letter code of its first labelled viewpoint
};

/// @brief Rooms and which rooms connect, from `connectivity.json` + `vp2room_label.json`.
///
/// One node per region with at least one labelled viewpoint (region_index ≥ 0; excluded
/// viewpoints count), nodes in ascending region index. An edge joins two different regions
/// when an `unobstructed` entry (either direction, not symmetrised in the files) links
/// included viewpoints of both. Viewpoints with region_index < 0 belong to no room.
class RoomGraph {
 public:
  RoomGraph() = default;
  /// @brief Builds the room graph of a navigation graph.
  explicit RoomGraph(const NavGraph& nav);

  /// @brief Number of rooms.
  int size() const { return static_cast<int>(nodes_.size()); }
  /// @brief Number of undirected edges.
  int num_edges() const { return num_edges_; }
  const std::vector<RoomNode>& nodes() const { return nodes_; }
  const RoomNode& node(int i) const { return nodes_[i]; }
  /// @brief Adjacent node indices of node i, ascending.
  const std::vector<int>& neighbours(int i) const { return adjacency_[i]; }
  /// @brief Number of rooms adjacent to node i.
  int degree(int i) const { return static_cast<int>(adjacency_[i].size()); }
  /// @brief True when nodes i and j share an edge.
  bool adjacent(int i, int j) const;
  /// @brief Every edge once as (i, j) with i < j, ascending.
  std::vector<std::pair<int, int>> edges() const;
  /// @brief Node index of a region index, or nullopt when that region is not a room.
  std::optional<int> find(int region_index) const;
  /// @brief True when every room is reachable from every other (an empty graph is connected).
  bool connected() const;

 private:
  std::vector<RoomNode> nodes_;
  std::vector<std::vector<int>> adjacency_;
  int num_edges_ = 0;
};

}  // namespace toponav::sim
