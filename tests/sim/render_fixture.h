#pragma once
// A hand-built furnished fixture for the rendering tests: a bedroom (region 0) and a kitchen
// (region 1) side by side, joined by a door, each with a window in an exterior wall, with the
// generator's material names so the procedural patterns apply. Built by hand rather than by
// the generator so that generator changes never move a golden image.
#include <algorithm>
#include <array>
#include <vector>

#include "sim/building.h"

namespace toponav::sim::test {

/// A rectangular hole in a wall: [s0, s1] along the wall, [z0, z1] in height, m.
struct Hole {
  float s0, s1, z0, z1;
};

/// Adds the wall plane x = coord (axis 0) or y = coord (axis 1) over [s0, s1] × [z0, z1] minus
/// the holes, facing `inward` (+1 / −1 along the plane's normal axis).
inline void add_wall(TriangleMesh& m, int axis, float coord, float s0, float s1, float z0, float z1,
                     const std::vector<Hole>& holes, int inward, int region, int material) {
  std::vector<float> cs = {s0, s1}, cz = {z0, z1};
  for (const Hole& h : holes) cs.insert(cs.end(), {h.s0, h.s1}), cz.insert(cz.end(), {h.z0, h.z1});
  std::sort(cs.begin(), cs.end());
  std::sort(cz.begin(), cz.end());
  auto P = [&](float s, float z) {
    return axis == 0 ? Eigen::Vector3f(coord, s, z) : Eigen::Vector3f(s, coord, z);
  };
  for (size_t i = 0; i + 1 < cs.size(); ++i)
    for (size_t j = 0; j + 1 < cz.size(); ++j) {
      const float a = cs[i], b = cs[i + 1], c = cz[j], d = cz[j + 1];
      if (b - a < 1e-4f || d - c < 1e-4f) continue;
      const float ms = 0.5f * (a + b), mz = 0.5f * (c + d);
      bool hole = false;
      for (const Hole& h : holes) hole = hole || (ms > h.s0 && ms < h.s1 && mz > h.z0 && mz < h.z1);
      if (hole) continue;
      // (s, z) counter-clockwise has normal +x for axis 0 and −y for axis 1.
      const bool forward = (axis == 0) == (inward > 0);
      if (forward) m.add_quad(P(a, c), P(b, c), P(b, d), P(a, d), region, -1, material);
      else m.add_quad(P(a, c), P(a, d), P(b, d), P(b, c), region, -1, material);
    }
}

inline Box make_box(double x0, double y0, double z0, double x1, double y1, double z1) {
  Box b;
  b.min = {x0, y0, z0};
  b.max = {x1, y1, z1};
  return b;
}

/// Bedroom x ∈ [0.05, 4.95], kitchen x ∈ [5.05, 8.95], both y ∈ [0.05, 3.95], z ∈ [0, 2.7].
/// Door in the shared wall at y ∈ [1.5, 2.4]; bedroom window in its south wall at x ∈ [1.5, 3.2],
/// kitchen window in its north wall at x ∈ [6.0, 7.6], both z ∈ [0.9, 2.1]. Viewpoints at the
/// room centres, 1.5 m up.
inline Building two_room_building() {
  Building b;
  b.id = "golden_two_rooms";
  TriangleMesh m;
  const int oak = m.material("floor_oak", {0.62f, 0.46f, 0.30f});
  const int tile = m.material("floor_tile", {0.80f, 0.80f, 0.78f});
  const int sage = m.material("paint_sage", {0.68f, 0.76f, 0.64f});
  const int cream = m.material("paint_cream", {0.90f, 0.84f, 0.70f});
  const int ceiling = m.material("ceiling_white", {0.92f, 0.92f, 0.90f});
  const int jamb = m.material("paint_white", {0.86f, 0.85f, 0.82f});
  const int bed = m.material("obj_bed", {0.75f, 0.45f, 0.40f});
  const int stand = m.material("obj_nightstand", {0.45f, 0.35f, 0.25f});
  const int counter = m.material("obj_counter", {0.55f, 0.58f, 0.62f});
  const int fridge = m.material("obj_fridge", {0.85f, 0.86f, 0.88f});
  const float z1 = 2.7f;
  const Hole door{1.5f, 2.4f, 0.0f, 2.1f};
  struct Room { float x0, x1; int floor, wall; };
  const Room rooms[2] = {{0.05f, 4.95f, oak, sage}, {5.05f, 8.95f, tile, cream}};
  for (int r = 0; r < 2; ++r) {
    const Room& R = rooms[r];
    m.add_quad({R.x0, 0.05f, 0}, {R.x1, 0.05f, 0}, {R.x1, 3.95f, 0}, {R.x0, 3.95f, 0}, r, -1, R.floor);
    m.add_quad({R.x0, 0.05f, z1}, {R.x0, 3.95f, z1}, {R.x1, 3.95f, z1}, {R.x1, 0.05f, z1}, r, -1, ceiling);
    const std::vector<Hole> south = r == 0 ? std::vector<Hole>{{1.5f, 3.2f, 0.9f, 2.1f}} : std::vector<Hole>{};
    const std::vector<Hole> north = r == 1 ? std::vector<Hole>{{6.0f, 7.6f, 0.9f, 2.1f}} : std::vector<Hole>{};
    add_wall(m, 1, 0.05f, R.x0, R.x1, 0, z1, south, +1, r, R.wall);
    add_wall(m, 1, 3.95f, R.x0, R.x1, 0, z1, north, -1, r, R.wall);
    add_wall(m, 0, R.x0, 0.05f, 3.95f, 0, z1, r == 1 ? std::vector<Hole>{door} : std::vector<Hole>{}, +1, r, R.wall);
    add_wall(m, 0, R.x1, 0.05f, 3.95f, 0, z1, r == 0 ? std::vector<Hole>{door} : std::vector<Hole>{}, -1, r, R.wall);
    b.regions.push_back({r, r == 0 ? 'b' : 'k', 0, make_box(R.x0, 0.05, 0.0, R.x1, 3.95, z1)});
  }
  // Door jambs and lintel inside the wall's thickness.
  m.add_quad({4.95f, 1.5f, 0}, {5.05f, 1.5f, 0}, {5.05f, 1.5f, 2.1f}, {4.95f, 1.5f, 2.1f}, 0, -1, jamb);
  m.add_quad({4.95f, 2.4f, 0}, {4.95f, 2.4f, 2.1f}, {5.05f, 2.4f, 2.1f}, {5.05f, 2.4f, 0}, 0, -1, jamb);
  m.add_quad({4.95f, 1.5f, 2.1f}, {5.05f, 1.5f, 2.1f}, {5.05f, 2.4f, 2.1f}, {4.95f, 2.4f, 2.1f}, 0, -1, jamb);

  struct Item { const char* cls; Box box; int region, material; };
  const Item items[] = {
      {"bed", make_box(0.3, 2.0, 0.0, 2.0, 3.9, 0.55), 0, bed},
      {"nightstand", make_box(2.1, 3.45, 0.0, 2.55, 3.9, 0.55), 0, stand},
      {"counter", make_box(8.3, 0.4, 0.0, 8.9, 3.4, 0.9), 1, counter},
      {"fridge", make_box(5.2, 3.2, 0.0, 5.9, 3.9, 1.8), 1, fridge},
  };
  int id = 0;
  for (const Item& it : items) {
    Object o;
    o.id = id;
    o.cls = it.cls;
    o.region = it.region;
    o.box = it.box;
    b.objects.push_back(o);
    m.add_box(it.box, it.region, id, it.material);
    ++id;
  }
  b.mesh = std::move(m);
  b.floors.push_back({0, 0.0, 2.7});
  for (int r = 0; r < 2; ++r) {
    Viewpoint v;
    v.id = r == 0 ? "bedroom" : "kitchen";
    v.position = {r == 0 ? 2.5 : 7.0, 2.0, 1.5};
    v.region_index = r;
    v.region_code = r == 0 ? 'b' : 'k';
    b.nav.viewpoints.push_back(v);
  }
  b.nav.reset_matrices();
  return b;
}

}  // namespace toponav::sim::test
