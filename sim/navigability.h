#pragma once
/// @file
/// @brief Viewpoints on free floor and the `unobstructed` / `visible` matrices by ray casting.
#include "sim/building.h"
#include "sim/procgen/layout.h"

namespace toponav::sim {

class RayScene;

/// @brief Navigability parameters (checked by the tests against MP3D's figures).
struct NavConfig {
  double camera_height = 1.5;   //!< m above the floor or tread
  double grid_spacing = 2.0;    //!< m between grid viewpoints in a room
  double door_offset = 0.7;     //!< m from a doorway's wall plane to its viewpoint
  double max_edge = 3.0;        //!< m, horizontal distance of a navigable hop
  double max_rise = 1.2;        //!< m, height difference of a navigable hop
  double body_halfwidth = 0.2;  //!< m, lateral offsets of the occlusion rays
  double low_ray_drop = 0.5;    //!< m below camera height of the second ray row
};

/// @brief Places viewpoints for a generated building's plan (anchors at doorways, a grid in
/// every room clear of furniture, points along every stair flight), then computes navigability.
void compute_navigability(Building& b, const Layout& L, const NavConfig& cfg = {});

/// @brief Fills `unobstructed` (near enough and the body-sized bundle of occlusion rays free,
/// door leaves ignored) and `visible` (camera-to-camera line of sight) for b.nav's viewpoints.
void link_viewpoints(Building& b, const NavConfig& cfg = {});

/// @brief Floor points (z = floor height) just inside each doorway of a room: its viewpoints
/// there link the room to its neighbours, so furniture keeps clear of them.
std::vector<Eigen::Vector3d> doorway_anchors(const Layout& L, const LayoutRoom& r,
                                             const NavConfig& cfg = {});

/// @brief MatterSim-style viewpoint id: 32 hex digits derived from (building id, index).
std::string viewpoint_id(const std::string& building_id, int index);

/// @brief The navigability test of one hop between two camera positions: within max_edge and
/// max_rise, and the body-sized bundle of six occlusion rays (two heights, three lateral offsets)
/// free in `scene`. link_viewpoints and the mesh importer's bridging both use it.
bool hop_free(const RayScene& scene, const Eigen::Vector3d& a, const Eigen::Vector3d& c, const NavConfig& cfg);

/// @brief True when every included viewpoint reaches every other one over `unobstructed`.
bool navigation_connected(const NavGraph& g);

/// @brief True when every region of b.regions holds at least one viewpoint.
bool every_region_has_viewpoint(const Building& b);

}  // namespace toponav::sim
