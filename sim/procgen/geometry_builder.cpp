#include "sim/procgen/geometry_builder.h"

#include <algorithm>
#include <cmath>

#include "sim/furniture/placement.h"
#include "sim/furniture/library.h"
#include "sim/rng.h"

namespace toponav::sim {
namespace {

using V = Eigen::Vector3f;

// Plain materials for the structural renderer (the appearance issue replaces them).
struct Palette {
  std::vector<std::pair<std::string, V>> walls = {
      {"paint_white", {0.86f, 0.85f, 0.82f}}, {"paint_cream", {0.90f, 0.84f, 0.70f}},
      {"paint_grey", {0.70f, 0.72f, 0.74f}},  {"paint_sage", {0.68f, 0.76f, 0.64f}},
      {"paint_blue", {0.62f, 0.72f, 0.84f}},  {"paint_rose", {0.86f, 0.70f, 0.68f}}};
  std::vector<std::pair<std::string, V>> floors = {
      {"floor_oak", {0.62f, 0.46f, 0.30f}},   {"floor_tile", {0.80f, 0.80f, 0.78f}},
      {"floor_carpet", {0.50f, 0.44f, 0.40f}}, {"floor_slate", {0.38f, 0.40f, 0.42f}},
      {"floor_walnut", {0.42f, 0.30f, 0.20f}}};
};

V object_colour(const std::string& cls) {
  // a stable muted colour per class, so a person can tell objects apart
  const uint64_t h = hash64(cls);
  return {0.35f + 0.5f * ((h & 0xff) / 255.0f), 0.35f + 0.5f * (((h >> 8) & 0xff) / 255.0f),
          0.35f + 0.5f * (((h >> 16) & 0xff) / 255.0f)};
}

/// Emits the wall pieces of one room side with its openings cut out, facing the room.
void emit_wall(TriangleMesh& m, const Layout& L, const LayoutRoom& r, int side, double zb,
               double zt, int region, int material) {
  const RoomSide rs = room_side(r, side);
  const double h = 0.5 * L.wall;
  const double plane = rs.coord + rs.inward * h;
  const double a = rs.s0 + h, b = rs.s1 - h;
  struct Hole { double s0, s1, z0, z1; };
  std::vector<Hole> holes;
  for (const Opening& o : L.openings)
    if (opening_on_side(o, L, r.index, side))
      holes.push_back({std::max(a, o.s0), std::min(b, o.s1), std::max(zb, o.z0), std::min(zt, o.z1)});
  if (r.outdoor) {  // railings on the exterior pieces of porches and balconies
    for (const auto& [e0, e1] : exterior_intervals(L, r.index, side))
      holes.push_back({std::max(a, e0), std::min(b, e1), zb + 1.0, zt});
  }
  std::vector<double> cuts = {a, b};
  for (const Hole& hh : holes) {
    if (hh.s0 > a && hh.s0 < b) cuts.push_back(hh.s0);
    if (hh.s1 > a && hh.s1 < b) cuts.push_back(hh.s1);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(), [](double x, double y) { return std::abs(x - y) < 1e-6; }),
             cuts.end());
  auto point = [&](double s, double z) {
    return rs.axis == 0 ? V(plane, s, z) : V(s, plane, z);
  };
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double s0 = cuts[i], s1 = cuts[i + 1];
    const double mid = 0.5 * (s0 + s1);
    std::vector<std::pair<double, double>> gaps;
    for (const Hole& hh : holes)
      if (hh.s0 <= mid && mid <= hh.s1 && hh.z1 > hh.z0) gaps.push_back({hh.z0, hh.z1});
    std::sort(gaps.begin(), gaps.end());
    double z = zb;
    auto quad = [&](double z0, double z1) {
      if (z1 - z0 < 1e-4) return;
      // counter-clockwise seen from inside the room
      const bool flip = (rs.axis == 0) == (rs.inward > 0);
      if (flip)
        m.add_quad(point(s0, z0), point(s0, z1), point(s1, z1), point(s1, z0), region, -1, material);
      else
        m.add_quad(point(s0, z0), point(s1, z0), point(s1, z1), point(s0, z1), region, -1, material);
    };
    for (const auto& [g0, g1] : gaps) {
      if (g0 > z) quad(z, g0);
      z = std::max(z, g1);
    }
    if (zt > z) quad(z, zt);
  }
}

/// The faces lining an opening through the wall (jambs, lintel, threshold or sill).
void emit_jambs(TriangleMesh& m, const Layout& L, const Opening& o, int region, int material) {
  const double h = 0.5 * L.wall;
  const float c0 = static_cast<float>(o.coord - h), c1 = static_cast<float>(o.coord + h);
  auto P = [&](double across, double s, double z) {
    return o.axis == 0 ? V(static_cast<float>(across), static_cast<float>(s), static_cast<float>(z))
                       : V(static_cast<float>(s), static_cast<float>(across), static_cast<float>(z));
  };
  // left and right jambs (planes s = s0, s = s1), lintel (z = z1), threshold (z = z0)
  m.add_quad(P(c0, o.s0, o.z0), P(c1, o.s0, o.z0), P(c1, o.s0, o.z1), P(c0, o.s0, o.z1), region, -1, material);
  m.add_quad(P(c0, o.s1, o.z0), P(c0, o.s1, o.z1), P(c1, o.s1, o.z1), P(c1, o.s1, o.z0), region, -1, material);
  m.add_quad(P(c0, o.s0, o.z1), P(c1, o.s0, o.z1), P(c1, o.s1, o.z1), P(c0, o.s1, o.z1), region, -1, material);
  m.add_quad(P(c0, o.s0, o.z0), P(c0, o.s1, o.z0), P(c1, o.s1, o.z0), P(c1, o.s0, o.z0), region, -1, material);
}

/// Index of a furniture model in the mesh's model library, copying it (and its materials, named
/// "<id>/<material>") on first use.
int mesh_model(TriangleMesh& m, const FurnitureModel& fm) {
  if (const int found = m.find_model(fm.id); found >= 0) return found;
  MeshModel mm;
  mm.name = fm.id;
  mm.vertices = fm.vertices;
  mm.uvs = fm.uvs;
  mm.triangles = fm.triangles;
  std::vector<int> mat(fm.materials.size());
  for (size_t i = 0; i < fm.materials.size(); ++i) {
    Material copy = fm.materials[i];
    copy.name = fm.id + "/" + copy.name;
    mat[i] = static_cast<int>(m.materials.size());
    m.materials.push_back(copy);
  }
  for (int t : fm.tri_material) mm.tri_material.push_back(mat[static_cast<size_t>(t)]);
  m.models.push_back(std::move(mm));
  return static_cast<int>(m.models.size()) - 1;
}

}  // namespace

Box room_interior_box(const Layout& L, const LayoutRoom& r) {
  const double h = 0.5 * L.wall;
  Box b;
  b.min = {r.rect.x0 + h, r.rect.y0 + h, L.floor_z(r.floor)};
  const double top = r.outdoor ? L.floor_z(r.top_floor) + L.storey : L.floor_z(r.top_floor) + L.ceiling;
  b.max = {r.rect.x1 - h, r.rect.y1 - h, top};
  return b;
}

Building build_geometry(const Layout& L, const FurnitureLibrary& lib) {
  Building b;
  b.id = L.id;
  for (int f = 0; f < L.num_floors; ++f) b.floors.push_back({f, L.floor_z(f), L.floor_z(f) + L.ceiling});
  TriangleMesh m;
  const Palette pal;
  const int jamb_mat = m.material("paint_white", pal.walls[0].second);
  const int ceiling_mat = m.material("ceiling_white", {0.92f, 0.92f, 0.90f});
  // Outdoor floors and stair treads draw from materials indoor rooms use too (every structure
  // material serves >= 3 room types, so colour alone does not give a room's type away).
  const std::pair<std::string, V> deck = {"floor_deck", {0.52f, 0.42f, 0.34f}};
  const std::vector<std::pair<std::string, V>> outdoor_floors = {deck, pal.floors[3], pal.floors[1]};
  const std::vector<std::pair<std::string, V>> tread_woods = {pal.floors[0], pal.floors[4], deck};
  for (const LayoutRoom& r : L.rooms) {
    const Box box = room_interior_box(L, r);
    b.regions.push_back({r.index, r.code, r.floor, box});
    const uint64_t h = hash64(L.id + "/room/" + std::to_string(r.index));
    const auto& wc = pal.walls[h % pal.walls.size()];
    const auto& fc = pal.floors[(h >> 16) % pal.floors.size()];
    const int wall_mat = m.material(wc.first, wc.second);
    const auto& oc = outdoor_floors[(h >> 32) % outdoor_floors.size()];
    const int floor_mat = r.outdoor ? m.material(oc.first, oc.second) : m.material(fc.first, fc.second);
    const V lo = box.min.cast<float>(), hi = box.max.cast<float>();
    m.add_quad({lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()},
               {lo.x(), hi.y(), lo.z()}, r.index, -1, floor_mat);
    if (!r.outdoor)
      m.add_quad({lo.x(), lo.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}, {hi.x(), hi.y(), hi.z()},
                 {hi.x(), lo.y(), hi.z()}, r.index, -1, ceiling_mat);
    for (int side = 0; side < 4; ++side) emit_wall(m, L, r, side, box.min.z(), box.max.z(), r.index, wall_mat);
  }
  for (const Opening& o : L.openings) emit_jambs(m, L, o, o.room_a, jamb_mat);
  for (size_t fi = 0; fi < L.flights.size(); ++fi) {
    const StairFlight& fl = L.flights[fi];
    const auto& tw = tread_woods[hash64(L.id + "/flight/" + std::to_string(fi)) % tread_woods.size()];
    const int stair_mat = m.material(tw.first, tw.second);
    const double run = (fl.x_end - fl.x_start) / fl.steps;  // signed
    const double rise = (fl.z_top - fl.z_bottom) / (fl.steps + 1);
    for (int i = 0; i < fl.steps; ++i) {
      const double xa = fl.x_start + i * run, xb = fl.x_start + (i + 1) * run;
      Box t;
      t.min = {std::min(xa, xb), fl.y0, fl.z_bottom};
      t.max = {std::max(xa, xb), fl.y1, fl.z_bottom + (i + 1) * rise};
      m.add_box(t, fl.room_at(0.5 * (xa + xb)), -1, stair_mat);
    }
    Box landing;
    landing.min = {std::min(fl.x_end, fl.landing_end), fl.y0, fl.z_bottom};
    landing.max = {std::max(fl.x_end, fl.landing_end), fl.y1, fl.z_top};
    m.add_box(landing, fl.upper_room, -1, stair_mat);
  }
  for (const Object& o : L.objects) {
    b.objects.push_back(o);
    const auto parts = object_model_placements(o, lib);
    if (parts.empty()) {
      m.add_box(o.box, o.region, o.id, m.material("obj_" + o.cls, object_colour(o.cls)));
      continue;
    }
    for (const auto& [model, world_T_model] : parts)
      m.add_instance(mesh_model(m, *model), world_T_model, o.region, o.id);
  }
  m.textures = lib.textures();
  b.mesh = std::move(m);
  return b;
}

}  // namespace toponav::sim
