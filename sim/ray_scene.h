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
  Eigen::Vector3f normal = Eigen::Vector3f::Zero(); //!< unit geometric normal, world frame (not oriented)
  int instance = -1;  //!< index into TriangleMesh::instances; -1 for structure
  float u = 0.0f;     //!< barycentric: hit = (1 − u − v)·v0 + u·v1 + v·v2 of `triangle`
  float v = 0.0f;     //!< barycentric (see u); interpolates the mesh's per-vertex UVs
};

/// @brief How a RayScene holds a mesh's instances.
enum class Instancing {
  kInstanced,  //!< each model traced once, placed by Embree instances (the default)
  kFlat,       //!< every triangle of the flat arrays in one geometry (the reference)
};

/// @brief A committed Embree scene. Thread-safe for queries after construction.
///
/// Hits report indices into the mesh's flat arrays whatever the mode, so `tri_region`,
/// `tri_object`, `tri_material` and the UVs of the hit triangle are read as for structure.
class RayScene {
 public:
  /// @param skip_passable leave out kTriPassable triangles (navigability rays pass door leaves)
  /// @param mode kInstanced traces each of mesh.models once; kFlat ignores mesh.instances
  explicit RayScene(const TriangleMesh& mesh, bool skip_passable = false,
                    Instancing mode = Instancing::kInstanced);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// @brief Closest hit along origin + t·dir for t in [tnear, tfar]; dir need not be unit.
  std::optional<RayHit> intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                  float tnear = 0.0f, float tfar = 1e30f) const;
  /// @brief True when the open segment a→b hits any triangle.
  bool occluded(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const;

  /// @brief Closest hits of up to 16 rays (a packet); invalid lanes have valid[i] == 0.
  /// Results: t[i] = inf and tri[i] = -1 on a miss; normals are unit, world frame. `bu`, `bv`
  /// (optional) receive the barycentrics of each hit (see RayHit::u).
  void intersect16(const int* valid, const float* ox, const float* oy, const float* oz,
                   const float* dx, const float* dy, const float* dz, float* t, int* tri,
                   float* nx, float* ny, float* nz, float* bu = nullptr, float* bv = nullptr) const;

  /// @brief Triangles Embree holds (structure plus one copy per traced model): what instancing saves.
  size_t traced_triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace toponav::sim
