#pragma once
/// @file
/// @brief The lit renderer's lights, one per region, and what it knows about each region's free
/// space so that most shadow rays need not be traced.
///
/// A region's light hangs under the top centre of its box; in elongated rooms it is a line along
/// the long axis (a corridor is lit end to end by one light, one shadow ray per pixel). It lights
/// only surfaces of its own region, so walls need no shadow rays: only what stands inside the box
/// can shadow them. Two conservative tests decide when a ray may be skipped; when they cannot
/// decide, the caller traces the ray, so culling changes speed, never the picture (up to the
/// 5 cm cells of the face grids at window edges, which are traced too).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/building.h"

namespace toponav::sim {

/// @brief Axis-aligned box in float, m.
struct Aabb {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f);
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(-1e30f);
  void grow(const Eigen::Vector3f& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  void grow(const Aabb& b) { lo = lo.cwiseMin(b.lo); hi = hi.cwiseMax(b.hi); }
  bool contains(const Eigen::Vector3f& p, float tol) const {
    return (p.array() >= lo.array() - tol).all() && (p.array() <= hi.array() + tol).all();
  }
};

/// @brief Which cells of one face of a region box are surely covered by a triangle lying in the
/// face's plane (5 cm cells; a cell counts only when its 8 neighbours are covered too, so cells
/// at the edge of a window are never called covered).
struct FaceGrid {
  int axis = -1;          //!< normal axis of the face (0 x, 1 y, 2 z); -1 = no grid
  float origin[2] = {0, 0};  //!< min corner in the face's two in-plane axes, m
  int n[2] = {0, 0};      //!< cells along them
  std::vector<uint8_t> covered;  //!< n[0] × n[1], row-major by the second axis
  float coverage = 0.0f;  //!< share of cells covered before the safety margin, 0..1

  /// @brief True when the in-plane point (a, b) lies in a surely covered cell.
  bool surely_covered(float a, float b) const;
};

/// @brief One region's light and free-space summary.
struct RoomLight {
  int region = -1;          //!< region index
  Aabb box;                 //!< the region's free space (Region::box)
  bool lamp = true;         //!< false when the box has no ceiling (porch, balcony): sun only
  Eigen::Vector3f a{0, 0, 0}, b{0, 0, 0};  //!< the light segment's ends (a == b: a point light)
  float reach = 2.5f;       //!< m: irradiance has fallen to half at this distance
  std::vector<Aabb> occluders;  //!< boxes around all geometry inside the free space
  bool trace_always = false;    //!< too much inside to cull: trace every shadow ray
  FaceGrid faces[6];        //!< by 2·axis + (max side ? 1 : 0); only faces the sun can leave by
};

/// @brief The lights of a building, built once per renderer.
class RoomLights {
 public:
  /// @param sun unit direction towards the sun (which faces get grids)
  /// @param drop m below the box top where a light hangs
  RoomLights(const TriangleMesh& mesh, const std::vector<Region>& regions, const Eigen::Vector3f& sun,
             float drop);

  /// @brief The light of a region index, or nullptr.
  const RoomLight* find(int region) const {
    return region >= 0 && region < static_cast<int>(slot_.size()) && slot_[region] >= 0
               ? &lights_[slot_[region]] : nullptr;
  }
  const std::vector<RoomLight>& lights() const { return lights_; }

  /// @brief Closest point of the light's segment to p.
  static Eigen::Vector3f nearest(const RoomLight& L, const Eigen::Vector3f& p);
  /// @brief True when the segment p → q, both inside the box, surely crosses no geometry.
  static bool surely_clear(const RoomLight& L, const Eigen::Vector3f& p, const Eigen::Vector3f& q);
  /// @brief True when the ray from p (inside the box) along `dir` surely leaves the box through
  /// a solid face (so direct sun cannot reach p).
  static bool surely_blocked(const RoomLight& L, const Eigen::Vector3f& p, const Eigen::Vector3f& dir);
  /// @brief Cheap ambient occlusion 0..1 (0 = open): darkening near the box's edges and around
  /// what stands in it, from distances alone (no rays).
  static float occlusion(const RoomLight& L, const Eigen::Vector3f& p);

 private:
  std::vector<RoomLight> lights_;
  std::vector<int> slot_;  //!< region index → index into lights_, -1 = none
};

}  // namespace toponav::sim
