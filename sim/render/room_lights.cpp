#include "sim/render/room_lights.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace toponav::sim {
namespace {

constexpr float kCell = 0.05f;        // m, face grid resolution
constexpr float kPlaneTol = 0.002f;   // m: a triangle this close to a face plane lies in it
constexpr float kInside = 0.02f;      // m: geometry this far inside a box counts as standing in it
constexpr float kContain = 0.03f;     // m: tolerance of "p is in the box" (hits lie on its faces)
constexpr int kMaxOccluders = 96;     // more than this and culling would cost more than it saves
constexpr int kRunLength = 12;        // structure triangles merged into one box (one add_box)

Aabb triangle_box(const TriangleMesh& m, size_t t) {
  Aabb b;
  for (uint32_t v : m.triangles[t]) b.grow(m.vertices[v]);
  return b;
}

bool overlaps_inside(const Aabb& t, const Aabb& box) {
  return (t.hi.array() > box.lo.array() + kInside).all() && (t.lo.array() < box.hi.array() - kInside).all();
}

bool segment_hits(const Eigen::Vector3f& p, const Eigen::Vector3f& q, const Aabb& b) {
  float t0 = 0.0f, t1 = 1.0f;
  for (int k = 0; k < 3; ++k) {
    const float d = q[k] - p[k];
    const float lo = b.lo[k] - 0.01f, hi = b.hi[k] + 0.01f;  // margin: stay conservative
    if (std::abs(d) < 1e-9f) {
      if (p[k] < lo || p[k] > hi) return false;
      continue;
    }
    float ta = (lo - p[k]) / d, tb = (hi - p[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// Sets up an empty grid over one face of `box`.
FaceGrid make_grid(const Aabb& box, int axis) {
  FaceGrid g;
  g.axis = axis;
  for (int i = 0; i < 2; ++i) {
    const int a = (axis + 1 + i) % 3;
    g.origin[i] = box.lo[a];
    g.n[i] = std::max(1, static_cast<int>(std::ceil((box.hi[a] - box.lo[a]) / kCell)));
  }
  g.covered.assign(static_cast<size_t>(g.n[0]) * g.n[1], 0);
  return g;
}

/// Marks the cells whose centres the triangle (projected into the face plane) covers.
void rasterize(FaceGrid& g, const TriangleMesh& m, size_t t) {
  const int a0 = (g.axis + 1) % 3, a1 = (g.axis + 2) % 3;
  float x[3], y[3];
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3f& v = m.vertices[m.triangles[t][i]];
    x[i] = (v[a0] - g.origin[0]) / kCell - 0.5f;  // cell-centre coordinates
    y[i] = (v[a1] - g.origin[1]) / kCell - 0.5f;
  }
  const float area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  if (std::abs(area) < 1e-9f) return;
  const float sgn = area > 0 ? 1.0f : -1.0f;
  const int i0 = std::max(0, static_cast<int>(std::floor(std::min({x[0], x[1], x[2]}))));
  const int i1 = std::min(g.n[0] - 1, static_cast<int>(std::ceil(std::max({x[0], x[1], x[2]}))));
  const int j0 = std::max(0, static_cast<int>(std::floor(std::min({y[0], y[1], y[2]}))));
  const int j1 = std::min(g.n[1] - 1, static_cast<int>(std::ceil(std::max({y[0], y[1], y[2]}))));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      bool in = true;
      for (int e = 0; e < 3 && in; ++e) {
        const int f = (e + 1) % 3;
        const float w = (x[f] - x[e]) * (static_cast<float>(j) - y[e]) - (y[f] - y[e]) * (static_cast<float>(i) - x[e]);
        in = sgn * w >= -1e-4f;
      }
      if (in) g.covered[static_cast<size_t>(j) * g.n[0] + i] = 1;
    }
}

/// Keeps a cell only when its 3×3 neighbourhood is covered (cells beyond the grid count as
/// covered: the face's own edges meet other faces there).
void erode(FaceGrid& g) {
  size_t raw = 0;
  std::vector<uint8_t> out(g.covered.size(), 0);
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      raw += g.covered[static_cast<size_t>(j) * g.n[0] + i];
      bool all = true;
      for (int dj = -1; dj <= 1 && all; ++dj)
        for (int di = -1; di <= 1 && all; ++di) {
          const int u = i + di, v = j + dj;
          if (u < 0 || v < 0 || u >= g.n[0] || v >= g.n[1]) continue;
          all = g.covered[static_cast<size_t>(v) * g.n[0] + u] != 0;
        }
      out[static_cast<size_t>(j) * g.n[0] + i] = all;
    }
  g.coverage = static_cast<float>(raw) / static_cast<float>(g.covered.size());
  g.covered = std::move(out);
}

}  // namespace

bool FaceGrid::surely_covered(float a, float b) const {
  if (axis < 0) return false;
  const int i = static_cast<int>(std::floor((a - origin[0]) / kCell));
  const int j = static_cast<int>(std::floor((b - origin[1]) / kCell));
  if (i < 0 || j < 0 || i >= n[0] || j >= n[1]) return false;
  return covered[static_cast<size_t>(j) * n[0] + i] != 0;
}

RoomLights::RoomLights(const TriangleMesh& m, const std::vector<Region>& regions, const Eigen::Vector3f& sun,
                       float drop) {
  int max_index = -1;
  for (const Region& r : regions) max_index = std::max(max_index, r.index);
  slot_.assign(static_cast<size_t>(max_index + 1), -1);
  for (const Region& r : regions) {
    if (r.index < 0 || slot_[r.index] >= 0) continue;
    RoomLight L;
    L.region = r.index;
    L.box.lo = r.box.min.cast<float>();
    L.box.hi = r.box.max.cast<float>();
    if (!((L.box.hi - L.box.lo).array() > 0.1f).all()) continue;  // degenerate: no light
    // Grids on the faces the sun can leave by, and on the top face, which tells a ceiling.
    for (int k = 0; k < 3; ++k) {
      if (sun[k] > 1e-6f || k == 2) L.faces[2 * k + 1] = make_grid(L.box, k);
      if (sun[k] < -1e-6f) L.faces[2 * k] = make_grid(L.box, k);
    }
    slot_[r.index] = static_cast<int>(lights_.size());
    lights_.push_back(std::move(L));
  }

  // Occluders: one box per object, and runs of consecutive structure triangles (stair treads).
  std::map<int, Aabb> objects;  // ordered, so occluder lists do not depend on hashing
  std::vector<int> last(lights_.size(), -2), run(lights_.size(), 0);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const Aabb tb = triangle_box(m, t);
    if (m.tri_object[t] >= 0) {
      objects[m.tri_object[t]].grow(tb);
      continue;
    }
    const Eigen::Vector3f ext = tb.hi - tb.lo;
    for (size_t i = 0; i < lights_.size(); ++i) {
      RoomLight& L = lights_[i];
      if (overlaps_inside(tb, L.box)) {
        if (last[i] == static_cast<int>(t) - 1 && run[i] < kRunLength) {
          L.occluders.back().grow(tb);
          ++run[i];
        } else {
          L.occluders.push_back(tb);
          run[i] = 1;
        }
        last[i] = static_cast<int>(t);
      }
      for (int k = 0; k < 3; ++k) {
        if (ext[k] > kPlaneTol) continue;
        const float c = 0.5f * (tb.lo[k] + tb.hi[k]);
        if (L.faces[2 * k].axis >= 0 && std::abs(c - L.box.lo[k]) < kPlaneTol) rasterize(L.faces[2 * k], m, t);
        if (L.faces[2 * k + 1].axis >= 0 && std::abs(c - L.box.hi[k]) < kPlaneTol) rasterize(L.faces[2 * k + 1], m, t);
      }
    }
  }
  for (const auto& [id, ob] : objects)
    for (RoomLight& L : lights_)
      if (overlaps_inside(ob, L.box)) L.occluders.push_back(ob);

  for (RoomLight& L : lights_) {
    for (FaceGrid& g : L.faces)
      if (g.axis >= 0) erode(g);
    L.trace_always = static_cast<int>(L.occluders.size()) > kMaxOccluders;
    L.lamp = L.faces[5].coverage >= 0.5f;  // no ceiling (porch, balcony): lit by the sun alone
    const Eigen::Vector3f size = L.box.hi - L.box.lo;
    const float z = std::max(L.box.hi.z() - drop, L.box.lo.z() + 0.5f * size.z());
    const Eigen::Vector3f c(0.5f * (L.box.lo.x() + L.box.hi.x()), 0.5f * (L.box.lo.y() + L.box.hi.y()), z);
    const int along = size.x() >= size.y() ? 0 : 1;
    const float lng = size[along], shrt = size[1 - along];
    const float half = std::max(0.0f, std::min(0.5f * (lng - shrt), 0.5f * lng - 0.8f));
    L.a = L.b = c;
    L.a[along] -= half;
    L.b[along] += half;
    L.reach = 2.0f + 0.25f * shrt;
  }
}

Eigen::Vector3f RoomLights::nearest(const RoomLight& L, const Eigen::Vector3f& p) {
  const Eigen::Vector3f ab = L.b - L.a;
  const float len2 = ab.squaredNorm();
  if (len2 <= 0.0f) return L.a;
  const float s = std::clamp((p - L.a).dot(ab) / len2, 0.0f, 1.0f);
  return L.a + s * ab;
}

bool RoomLights::surely_clear(const RoomLight& L, const Eigen::Vector3f& p, const Eigen::Vector3f& q) {
  if (L.trace_always || !L.box.contains(p, kContain) || !L.box.contains(q, kContain)) return false;
  for (const Aabb& o : L.occluders)
    if (segment_hits(p, q, o)) return false;
  return true;
}

bool RoomLights::surely_blocked(const RoomLight& L, const Eigen::Vector3f& p, const Eigen::Vector3f& dir) {
  if (!L.box.contains(p, kContain)) return false;
  float t_exit = 1e30f;
  int face = -1;
  for (int k = 0; k < 3; ++k) {
    if (dir[k] > 1e-6f) {
      const float t = (L.box.hi[k] - p[k]) / dir[k];
      if (t < t_exit) t_exit = t, face = 2 * k + 1;
    } else if (dir[k] < -1e-6f) {
      const float t = (L.box.lo[k] - p[k]) / dir[k];
      if (t < t_exit) t_exit = t, face = 2 * k;
    }
  }
  if (face < 0) return false;
  const int k = face / 2;
  // A grazing ray crosses the face plane far from where it crosses a triangle lying a hair off it.
  if (std::abs(dir[k]) < 0.05f) return false;
  const Eigen::Vector3f e = p + std::max(t_exit, 0.0f) * dir;
  const FaceGrid& g = L.faces[face];
  return g.surely_covered(e[(k + 1) % 3], e[(k + 2) % 3]);
}

float RoomLights::occlusion(const RoomLight& L, const Eigen::Vector3f& p) {
  if (!L.box.contains(p, kContain)) return 0.0f;
  constexpr float kEdge = 0.5f, kContact = 0.35f;  // m: reach of the darkening
  constexpr float kOnBox2 = 0.015f * 0.015f;       // m²: p lies on that box (its own object)
  float o = 0.0f;
  for (int k = 0; k < 3; ++k) {
    const float d0 = p[k] - L.box.lo[k], d1 = L.box.hi[k] - p[k];
    if (d0 > kInside && d0 < kEdge) o += (1.0f - d0 / kEdge) * (1.0f - d0 / kEdge);
    if (d1 > kInside && d1 < kEdge) o += (1.0f - d1 / kEdge) * (1.0f - d1 / kEdge);
  }
  // Per-axis rejection first: most boxes are far from most pixels.
  const float px = p.x(), py = p.y(), pz = p.z();
  for (const Aabb& b : L.occluders) {
    const float dx = std::max({b.lo.x() - px, px - b.hi.x(), 0.0f});
    if (dx >= kContact) continue;
    const float dy = std::max({b.lo.y() - py, py - b.hi.y(), 0.0f});
    if (dy >= kContact) continue;
    const float dz = std::max({b.lo.z() - pz, pz - b.hi.z(), 0.0f});
    const float d2 = dx * dx + dy * dy + dz * dz;
    if (d2 <= kOnBox2 || d2 >= kContact * kContact) continue;
    const float f = 1.0f - std::sqrt(d2) / kContact;
    o += 0.8f * f * f;
  }
  return std::min(o, 1.0f);
}

}  // namespace toponav::sim
