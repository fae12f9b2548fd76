#include "sim/building.h"

#include <cstdio>

#include "sim/bounds.h"

namespace toponav::sim {

std::vector<int> NavGraph::neighbours(int i) const {
  std::vector<int> out;
  if (!viewpoints[i].included) return out;
  for (int j = 0; j < size(); ++j)
    if (j != i && unobstructed[i][j] && viewpoints[j].included) out.push_back(j);
  return out;
}

std::optional<int> NavGraph::find(const std::string& id) const {
  for (int i = 0; i < size(); ++i)
    if (viewpoints[i].id == id) return i;
  return std::nullopt;
}

void NavGraph::reset_matrices() {
  const size_t n = viewpoints.size();
  unobstructed.assign(n, std::vector<uint8_t>(n, 0));
  visible.assign(n, std::vector<uint8_t>(n, 0));
}

void TriangleMesh::add_quad(const Eigen::Vector3f& v0, const Eigen::Vector3f& v1,
                            const Eigen::Vector3f& v2, const Eigen::Vector3f& v3, int region,
                            int object, int material, uint8_t flags) {
  const uint32_t b = static_cast<uint32_t>(vertices.size());
  vertices.insert(vertices.end(), {v0, v1, v2, v3});
  // Vertices pushed by hand before (tests do) have no UVs: pad so the arrays stay parallel.
  uvs.resize(b, Eigen::Vector2f::Zero());
  const float su = (v1 - v0).norm(), sv = (v3 - v0).norm();
  uvs.insert(uvs.end(), {Eigen::Vector2f(0, 0), Eigen::Vector2f(su, 0), Eigen::Vector2f(su, sv),
                         Eigen::Vector2f(0, sv)});
  triangles.push_back({b, b + 1, b + 2});
  triangles.push_back({b, b + 2, b + 3});
  for (int k = 0; k < 2; ++k) {
    tri_region.push_back(region);
    tri_object.push_back(object);
    tri_material.push_back(material);
    tri_flags.push_back(flags);
  }
}

void TriangleMesh::add_box(const Box& box, int region, int object, int material, uint8_t flags) {
  const Eigen::Vector3f a = box.min.cast<float>(), b = box.max.cast<float>();
  auto v = [&](int x, int y, int z) {
    return Eigen::Vector3f(x ? b.x() : a.x(), y ? b.y() : a.y(), z ? b.z() : a.z());
  };
  add_quad(v(0, 0, 0), v(0, 1, 0), v(1, 1, 0), v(1, 0, 0), region, object, material, flags);  // -z
  add_quad(v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1), region, object, material, flags);  // +z
  add_quad(v(0, 0, 0), v(1, 0, 0), v(1, 0, 1), v(0, 0, 1), region, object, material, flags);  // -y
  add_quad(v(0, 1, 0), v(0, 1, 1), v(1, 1, 1), v(1, 1, 0), region, object, material, flags);  // +y
  add_quad(v(0, 0, 0), v(0, 0, 1), v(0, 1, 1), v(0, 1, 0), region, object, material, flags);  // -x
  add_quad(v(1, 0, 0), v(1, 1, 0), v(1, 1, 1), v(1, 0, 1), region, object, material, flags);  // +x
}

int TriangleMesh::material(const std::string& name, const Eigen::Vector3f& albedo) {
  for (size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return static_cast<int>(i);
  Material m;
  m.name = name;
  m.albedo = albedo;
  materials.push_back(m);
  return static_cast<int>(materials.size()) - 1;
}

int TriangleMesh::find_model(const std::string& name) const {
  for (size_t i = 0; i < models.size(); ++i)
    if (models[i].name == name) return static_cast<int>(i);
  return -1;
}

int TriangleMesh::add_instance(int model, const Eigen::Affine3f& world_T_model, int region,
                               int object, uint8_t flags) {
  const MeshModel& m = models.at(static_cast<size_t>(model));
  MeshInstance inst;
  inst.model = model;
  inst.world_T_model = world_T_model;
  inst.region = region;
  inst.object = object;
  inst.flags = flags;
  inst.first_triangle = static_cast<uint32_t>(triangles.size());
  inst.first_vertex = static_cast<uint32_t>(vertices.size());
  uvs.resize(vertices.size(), Eigen::Vector2f::Zero());
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    vertices.push_back(world_T_model * m.vertices[v]);
    uvs.push_back(v < m.uvs.size() ? m.uvs[v] : Eigen::Vector2f::Zero());
  }
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    triangles.push_back({inst.first_vertex + tri[0], inst.first_vertex + tri[1], inst.first_vertex + tri[2]});
    tri_region.push_back(region);
    tri_object.push_back(object);
    tri_material.push_back(m.tri_material[t]);
    tri_flags.push_back(flags);
  }
  instances.push_back(inst);
  return static_cast<int>(instances.size()) - 1;
}

int TriangleMesh::instance_of(size_t triangle) const {
  // instances are appended in order, so their first triangles ascend
  size_t lo = 0, hi = instances.size();
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (instances[mid].first_triangle <= triangle) lo = mid + 1;
    else hi = mid;
  }
  if (lo == 0) return -1;
  const MeshInstance& inst = instances[lo - 1];
  const size_t n = models[static_cast<size_t>(inst.model)].triangles.size();
  return triangle < inst.first_triangle + n ? static_cast<int>(lo - 1) : -1;
}

const Region* Building::find_region(int index) const {
  for (const auto& r : regions)
    if (r.index == index) return &r;
  return nullptr;
}

char Building::region_code(int index) const {
  if (const Region* r = find_region(index)) return r->code;
  for (const auto& v : nav.viewpoints)
    if (v.region_index == index && v.region_code) return v.region_code;
  return 0;
}

std::string TriangleMesh::coordinate_problem() const {
  for (size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3f& v = vertices[i];
    if (v.allFinite() && v.cwiseAbs().maxCoeff() <= static_cast<float>(kMaxCoordinate)) continue;
    char xyz[96];
    std::snprintf(xyz, sizeof xyz, "(%g, %g, %g)", v.x(), v.y(), v.z());
    return std::string("a vertex ") + xyz + (v.allFinite() ? " lies beyond 1e6 m" : " is not finite");
  }
  return "";
}

}  // namespace toponav::sim
