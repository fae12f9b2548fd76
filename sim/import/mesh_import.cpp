// import-mesh: REGIONS.json and a mesh file → a Building whose graph comes from the mesh.
#include "sim/import/mesh_import.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <queue>

#include "sim/error.h"
#include "sim/import/mesh_load.h"
#include "sim/import/mesh_viewpoints.h"
#include "sim/region_codes.h"

namespace toponav::sim {
namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

constexpr double kStoreyGap = 1.0;  // m between floor levels of different storeys

/// Region of every triangle: its centroid pushed off the surface along its normal, so a floor
/// belongs to the room above it and a wall to the room it faces.
void label_triangles(TriangleMesh& mesh, const std::vector<RegionSpec>& regions, double nudge) {
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vector3d a = mesh.vertices[tri[0]].cast<double>(), b = mesh.vertices[tri[1]].cast<double>(),
                   c = mesh.vertices[tri[2]].cast<double>();
    Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    n = len > 0 ? Vector3d(n / len) : Vector3d::Zero();
    mesh.tri_region[t] = region_at(regions, (a + b + c) / 3.0 + nudge * n);
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Storeys from the floor levels of the rooms (stairs only when there is nothing else).
std::vector<Floor> storeys(const std::vector<RegionSpec>& regions, const std::vector<double>& level) {
  struct Level { double z, top; };
  std::vector<Level> lv;
  for (bool stairs : {false, true}) {
    for (size_t r = 0; r < regions.size(); ++r)
      if ((regions[r].code == 's') == stairs && !std::isnan(level[r])) lv.push_back({level[r], regions[r].z1});
    if (!lv.empty()) break;
  }
  std::sort(lv.begin(), lv.end(), [](const Level& a, const Level& b) { return a.z < b.z; });
  std::vector<Floor> floors;
  for (size_t i = 0; i < lv.size();) {
    size_t e = i + 1;
    while (e < lv.size() && lv[e].z - lv[e - 1].z <= kStoreyGap) ++e;
    std::vector<double> z, top;
    for (size_t k = i; k < e; ++k) z.push_back(lv[k].z), top.push_back(lv[k].top);
    floors.push_back({static_cast<int>(floors.size()), median(z), median(top)});
    i = e;
  }
  return floors;
}

int nearest_floor(const std::vector<Floor>& floors, double z) {
  int best = 0;
  for (size_t f = 0; f < floors.size(); ++f)
    if (std::abs(floors[f].z_floor - z) < std::abs(floors[best].z_floor - z)) best = static_cast<int>(f);
  return best;
}

std::vector<int> component_sizes(const NavGraph& g) {
  std::vector<int> comp(g.size(), -1), sizes;
  for (int s = 0; s < g.size(); ++s) {
    if (comp[s] >= 0 || !g.viewpoints[s].included) continue;
    const int c = static_cast<int>(sizes.size());
    sizes.push_back(0);
    std::queue<int> q;
    q.push(s);
    comp[s] = c;
    while (!q.empty()) {
      const int u = q.front();
      q.pop();
      ++sizes[c];
      for (int v : g.neighbours(u))
        if (comp[v] < 0) comp[v] = c, q.push(v);
    }
  }
  std::sort(sizes.rbegin(), sizes.rend());
  return sizes;
}

std::string format_point(const Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return buf;
}

/// Programmer-set parameters, checked once: nonsense here would loop or place nothing.
void check_config(const MeshImportConfig& c) {
  const bool ok = c.grid_spacing > 0 && c.stair_spacing > 0 && c.lattice >= 0.05 && c.clearance >= 0 &&
                  c.headroom > 0 && c.floor_band >= 0 && c.min_floor_normal_z > 0 && c.min_floor_normal_z <= 1 &&
                  c.nudge >= 0 && c.nav.camera_height > 0 && c.nav.max_edge > 0 && c.nav.max_rise >= 0;
  if (!ok) throw Error("import-mesh config", "spacings, lattice (>= 0.05 m), heights and normal bound must be positive");
}

}  // namespace

MeshImportResult import_mesh(const fs::path& mesh_file, const fs::path& regions_file,
                             const std::string& building_id, const MeshImportConfig& cfg,
                             const MeshImportProgress& progress) {
  auto say = [&](const std::string& m) { if (progress) progress(m); };
  if (building_id.empty()) throw Error("import-mesh", "empty building id");
  check_config(cfg);
  // REGIONS.json first: it is cheap to check and names the up axis the mesh needs.
  const RegionsFile rf = read_regions_file(regions_file);
  say("reading " + mesh_file.string());
  LoadedMesh loaded = load_mesh_file(mesh_file, rf.up);
  TriangleMesh& mesh = loaded.mesh;
  label_triangles(mesh, rf.regions, cfg.nudge);

  MeshImportResult res;
  res.source_bounds = loaded.source_bounds;
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    res.door_triangles += (mesh.tri_flags[t] & kTriPassable) != 0;
    res.stair_triangles += loaded.tri_stair[t] != 0;
  }
  say("probing the floor of " + std::to_string(rf.regions.size()) + " regions (" +
      std::to_string(mesh.num_triangles()) + " triangles)");
  const ViewpointPlacement placed = place_viewpoints(mesh, loaded.tri_stair, rf.regions, cfg);
  if (placed.viewpoints.empty())
    throw Error(regions_file.string(),
                "no floor found in any region; the mesh spans " + format_point(loaded.source_bounds.min) +
                    " to " + format_point(loaded.source_bounds.max) + " in its own frame (check \"up\")");

  Building& b = res.building;
  b.id = building_id;
  b.camera_height = cfg.nav.camera_height;
  b.floors = storeys(rf.regions, placed.region_floor);
  if (b.floors.empty()) {  // only stairs outside every region found floor: one storey at their foot
    double z = placed.viewpoints.front().p.z();
    for (const FloorPoint& fp : placed.viewpoints) z = std::min(z, fp.p.z());
    b.floors.push_back({0, z, z + 2.7});
  }
  for (size_t r = 0; r < rf.regions.size(); ++r) {
    const RegionSpec& spec = rf.regions[r];
    const double level = std::isnan(placed.region_floor[r]) ? spec.z0 : placed.region_floor[r];
    b.regions.push_back({static_cast<int>(r), spec.code, nearest_floor(b.floors, level), spec.bounds()});
  }
  for (const FloorPoint& fp : placed.viewpoints) {
    Viewpoint vp;
    vp.id = viewpoint_id(b.id, b.nav.size());
    vp.position = fp.p + Vector3d(0, 0, cfg.nav.camera_height);
    vp.height = cfg.nav.camera_height;
    vp.region_index = fp.region;
    vp.region_code = fp.region >= 0 ? rf.regions[fp.region].code : 0;
    b.nav.viewpoints.push_back(vp);
  }
  for (size_t r = 0; r < rf.regions.size(); ++r) {
    const bool any = std::any_of(b.nav.viewpoints.begin(), b.nav.viewpoints.end(),
                                 [&](const Viewpoint& v) { return v.region_index == static_cast<int>(r); });
    if (!any)
      res.warnings.push_back("region " + std::to_string(r) + " ('" + rf.regions[r].name +
                             "'): no floor found, so it has no viewpoint");
  }
  b.mesh = std::move(mesh);

  say("linking " + std::to_string(b.nav.size()) + " viewpoints");
  link_viewpoints(b, cfg.nav);
  const std::vector<int> sizes = component_sizes(b.nav);
  res.components = static_cast<int>(sizes.size());
  if (sizes.size() > 1) {
    std::string list;
    for (size_t i = 0; i < sizes.size() && i < 8; ++i) list += (i ? ", " : "") + std::to_string(sizes[i]);
    if (sizes.size() > 8) list += ", ...";
    res.warnings.push_back("navigation graph is disconnected: " + std::to_string(sizes.size()) +
                           " components of " + list + " viewpoints");
  }
  return res;
}

}  // namespace toponav::sim
