#include "sim/furniture/simplify.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace toponav::sim {
namespace {

/// Rebuilds m's triangles from per-material index lists: drops degenerate triangles and unused
/// vertices, renumbering vertices by first use.
void rebuild(FurnitureModel& m, const std::map<int, std::vector<unsigned>>& by_material) {
  std::vector<int> remap(m.vertices.size(), -1);
  FurnitureModel out;
  for (const auto& [material, idx] : by_material)
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
      const unsigned a = idx[t], b = idx[t + 1], c = idx[t + 2];
      if (a == b || b == c || a == c) continue;
      const Eigen::Vector3f n = (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
      if (n.squaredNorm() < 1e-20f) continue;
      std::array<uint32_t, 3> tri;
      for (int k = 0; k < 3; ++k) {
        const unsigned v = idx[t + k];
        if (remap[v] < 0) {
          remap[v] = static_cast<int>(out.vertices.size());
          out.vertices.push_back(m.vertices[v]);
          out.uvs.push_back(m.uvs[v]);
        }
        tri[k] = static_cast<uint32_t>(remap[v]);
      }
      out.triangles.push_back(tri);
      out.tri_material.push_back(material);
    }
  m.vertices = std::move(out.vertices);
  m.uvs = std::move(out.uvs);
  m.triangles = std::move(out.triangles);
  m.tri_material = std::move(out.tri_material);
}

/// Simplifies one index list to at most `target` indices.
std::vector<unsigned> simplify(std::vector<unsigned> idx, size_t target, const FurnitureModel& m) {
  const float* pos = m.vertices[0].data();
  const size_t nv = m.vertices.size(), stride = sizeof(Eigen::Vector3f);
  std::vector<unsigned> out(idx.size());
  // Errors are relative to the whole model's extent (the unit box): 1 % is about a centimetre.
  for (float error : {0.01f, 0.02f, 0.05f, 0.1f}) {
    if (idx.size() <= target) return idx;
    const size_t n = meshopt_simplify(out.data(), idx.data(), idx.size(), pos, nv, stride, target, error, 0, nullptr);
    idx.assign(out.begin(), out.begin() + static_cast<long>(n));
  }
  for (size_t goal = target; idx.size() > target && goal >= 3; goal = goal * 3 / 4) {
    const size_t n = meshopt_simplifySloppy(out.data(), idx.data(), idx.size(), pos, nv, stride, goal, 1.0f, nullptr);
    if (n <= target) return {out.begin(), out.begin() + static_cast<long>(n)};
  }
  return idx.size() <= target ? idx : std::vector<unsigned>();
}

}  // namespace

void decimate(FurnitureModel& m, size_t max_triangles) {
  m.uvs.resize(m.vertices.size(), Eigen::Vector2f::Zero());
  std::map<int, std::vector<unsigned>> by_material;
  std::map<int, double> area;
  double total_area = 0.0;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    auto& idx = by_material[m.tri_material[t]];
    idx.insert(idx.end(), tri.begin(), tri.end());
    const double a = 0.5 * (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]).norm();
    area[m.tri_material[t]] += a;
    total_area += a;
  }
  if (m.triangles.size() > max_triangles) {
    // Each material gets its own budget: simplified together, thin parts (leaves, a chain) are the
    // cheapest to collapse and vanish first. The share mixes triangle count (detail) and area
    // (how much of the view it fills); every part keeps a few triangles.
    const double n = static_cast<double>(m.triangles.size());
    const size_t floor_tris = std::min<size_t>(8, max_triangles / (2 * by_material.size()));
    size_t reserved = 0;
    for (const auto& [mat, idx] : by_material) reserved += std::min(idx.size() / 3, floor_tris);
    const double spare = static_cast<double>(max_triangles > reserved ? max_triangles - reserved : 0);
    for (auto& [mat, idx] : by_material) {
      const size_t tris = idx.size() / 3;
      const double share = 0.5 * tris / n + 0.5 * (total_area > 0 ? area[mat] / total_area : tris / n);
      const size_t budget = std::min(tris, std::min(tris, floor_tris) + static_cast<size_t>(std::floor(share * spare)));
      idx = simplify(idx, 3 * budget, m);
    }
  }
  rebuild(m, by_material);
}

}  // namespace toponav::sim
