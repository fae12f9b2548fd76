#include "sim/object_visibility.h"

#include <algorithm>

#include "sim/ray_scene.h"

namespace toponav::sim {

std::vector<std::vector<int>> visible_objects(const Building& b, double range) {
  std::vector<std::vector<int>> out(b.nav.size());
  if (!b.mesh) return out;
  const RayScene scene(*b.mesh);
  for (int i = 0; i < b.nav.size(); ++i) {
    const Eigen::Vector3d cam = b.nav.viewpoints[i].position;
    for (const Object& obj : b.objects) {
      const Eigen::Vector3d d = obj.box.center() - cam;
      if (d.norm() > range || d.norm() < 1e-6) continue;
      const auto hit = scene.intersect(cam.cast<float>(), d.normalized().cast<float>());
      if (hit && b.mesh->tri_object[hit->triangle] == obj.id) out[i].push_back(obj.id);
    }
    std::sort(out[i].begin(), out[i].end());
  }
  return out;
}

std::vector<int> viewpoints_seeing(const std::vector<std::vector<int>>& visible, int object_id) {
  std::vector<int> out;
  for (size_t i = 0; i < visible.size(); ++i)
    if (std::binary_search(visible[i].begin(), visible[i].end(), object_id)) out.push_back(static_cast<int>(i));
  return out;
}

}  // namespace toponav::sim
