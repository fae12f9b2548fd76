#pragma once
/// @file
/// @brief Embree ray queries over a TriangleMesh (Embree stays private to ray_scene.cpp).
#include <Eigen/Core>
#include <memory>
#include <optional>

#include "sim/building.h"

namespace toponav::sim {

/// @brief A ray hit: distance along the (unit) direction, triangle index, geometric normal.
struct RayHit {
  float t = 0.0f;                                   //!< m along the ray
  int triangle = -1;                                //!< index into TriangleMesh::triangles
  Eigen::Vector3f normal = Eigen::Vector3f::Zero(); //!< unit geometric normal (not oriented)
};

/// @brief A committed Embree scene. Thread-safe for queries after construction.
class RayScene {
 public:
  /// @param skip_passable leave out kTriPassable triangles (navigability rays pass door leaves)
  explicit RayScene(const TriangleMesh& mesh, bool skip_passable = false);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// @brief Closest hit along origin + t·dir for t in [tnear, tfar]; dir need not be unit.
  std::optional<RayHit> intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                  float tnear = 0.0f, float tfar = 1e30f) const;
  /// @brief True when the open segment a→b hits any triangle.
  bool occluded(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const;

  /// @brief Closest hits of up to 16 rays (a packet); invalid lanes have valid[i] == 0.
  /// Results: t[i] = inf and tri[i] = -1 on a miss.
  void intersect16(const int* valid, const float* ox, const float* oy, const float* oz,
                   const float* dx, const float* dy, const float* dz, float* t, int* tri,
                   float* nx, float* ny, float* nz) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace toponav::sim
