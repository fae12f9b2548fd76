#include "sim/import/mesh_viewpoints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "sim/import/mesh_bridge.h"
#include "sim/ray_scene.h"

namespace toponav::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector3f;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kBelowRegion = 0.5;   // m a floor may lie below its region's bottom
constexpr double kFoot = 0.15;         // m, half the side of the stance a floor point needs
constexpr double kFootStep = 0.25;     // m the stance may rise or drop (a tread's rise)
constexpr double kLevelGap = 1.0;      // m between two levels in one column (stacked flights)
constexpr double kStairClearance = 0.15;  // m free round a stance on a stair: a spiral's walking line
                                          // runs ~0.3 m from its newel and its handrail
constexpr double kStairLattice = 0.2;  // m between probes over stairs: a winder's tread is ~0.2 m wide where one walks
constexpr double kFlightStep = 0.6;    // m of rise between two viewpoints kept in one spot of a flight
                                       // (treads that wind over each other): hops stay within max_rise
constexpr size_t kPocketCandidates = 12;  // lattice points (~2 m² at 0.4 m) of floor a pocket has at most

/// A candidate floor point and the lattice column it came from.
struct Sample {
  FloorPoint fp;
  long column;
};

/// Downward probes of the floor on a lattice of columns.
class FloorProbe {
 public:
  FloorProbe(const RayScene& scene, const std::vector<uint8_t>& tri_stair,
             const std::vector<RegionSpec>& regions, const MeshImportConfig& cfg)
      : scene_(scene), tri_stair_(tri_stair), regions_(regions), cfg_(cfg) {}

  /// Every standable surface in column (x, y) within the vertical span of the regions above it.
  void column(double x, double y, long id, double clearance, std::vector<Sample>& out) const {
    double top = -1e300, bottom = 1e300;
    for (const RegionSpec& r : regions_)
      if (r.contains_xy({x, y})) top = std::max(top, r.z1), bottom = std::min(bottom, r.z0);
    if (top < bottom) return;
    bottom -= kBelowRegion;
    double z = top + 0.01;
    for (int guard = 0; guard < 64 && z > bottom; ++guard) {
      const auto hit = scene_.intersect(Vector3f(x, y, z), Vector3f(0, 0, -1), 0.0f, static_cast<float>(z - bottom));
      if (!hit) break;
      // float hits carry noise of ~1e-7 m; a tenth of a millimetre keeps heights readable
      const double h = std::round((z - hit->t) * 1e4) / 1e4;
      if (std::abs(hit->normal.z()) >= cfg_.min_floor_normal_z) consider(x, y, h, hit->triangle, id, clearance, out);
      z = h - 1e-3;
    }
  }

 private:
  void consider(double x, double y, double h, int tri, long id, double clearance,
                std::vector<Sample>& out) const {
    const Vector3f foot(x, y, h);
    if (scene_.occluded(foot + Vector3f(0, 0, 0.02f), foot + Vector3f(0, 0, cfg_.headroom))) return;
    // A stance, not a rail or a ledge: the floor goes on around the point.
    bool level = true;
    for (const Vector2d& d : {Vector2d(kFoot, 0), Vector2d(-kFoot, 0), Vector2d(0, kFoot), Vector2d(0, -kFoot)}) {
      const Vector3f o(x + d.x(), y + d.y(), h + kFootStep + 0.05);
      const auto hit = scene_.intersect(o, Vector3f(0, 0, -1), 0.0f, 2 * kFootStep + 0.05f);
      if (!hit) return;
      level = level && std::abs(o.z() - hit->t - h) < 0.03;
    }
    // Region at knee height, else just above kBelowRegion: a region drawn from a little above
    // its floor still owns it.
    int region = region_at(regions_, {x, y, h + 0.3});
    if (region < 0) region = region_at(regions_, {x, y, h + kBelowRegion + 0.05});
    // Treads: stair geometry, or uneven floor in a stairs region (its level floor is a room's).
    const bool stair = tri_stair_[tri] || (region >= 0 && regions_[region].code == 's' && !level);
    if (region < 0 && !stair) return;
    // Clear of walls and furniture at body heights, so hops do not graze them; a stair is
    // narrow by design (newel, balusters, handrail within a body's width), so less there.
    const double clear = stair ? std::min(clearance, kStairClearance) : clearance;
    for (double bh : {0.5, 1.0, cfg_.nav.camera_height})
      for (int k = 0; k < 8; ++k) {
        const double a = k * 3.14159265358979 / 4;
        const Vector3f c(x, y, h + bh);
        const Vector3f e = c + Vector3f(std::cos(a), std::sin(a), 0) * static_cast<float>(clear);
        if (scene_.occluded(c, e)) return;
      }
    out.push_back({{{x, y, h}, region, stair}, id});
  }

  const RayScene& scene_;
  const std::vector<uint8_t>& tri_stair_;
  const std::vector<RegionSpec>& regions_;
  const MeshImportConfig& cfg_;
};

void probe_box(const FloorProbe& probe, Vector2d lo, Vector2d hi, double step, double clearance,
               long& next_column, std::vector<Sample>& out) {
  const int nx = std::max(1, static_cast<int>(std::floor((hi.x() - lo.x()) / step)));
  const int ny = std::max(1, static_cast<int>(std::floor((hi.y() - lo.y()) / step)));
  // centred, so a room's lattice is symmetric about its middle
  const double x0 = 0.5 * (lo.x() + hi.x()) - 0.5 * (nx - 1) * step;
  const double y0 = 0.5 * (lo.y() + hi.y()) - 0.5 * (ny - 1) * step;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) probe.column(x0 + i * step, y0 + j * step, next_column++, clearance, out);
}

/// The floor level of a room: the lowest height that a tenth of its columns agree on, so a
/// stray low surface does not count and furniture tops (above it) do not either.
double floor_level(const std::vector<Sample>& s, int region) {
  std::map<long, double> lowest;
  for (const Sample& x : s)
    if (x.fp.region == region && !x.fp.stair) {
      auto [it, fresh] = lowest.emplace(x.column, x.fp.p.z());
      if (!fresh) it->second = std::min(it->second, x.fp.p.z());
    }
  if (lowest.empty()) return kNaN;
  std::vector<double> h;
  for (const auto& [c, z] : lowest) h.push_back(z);
  std::sort(h.begin(), h.end());
  const size_t support = std::max<size_t>(1, (h.size() + 9) / 10);
  for (size_t i = 0, j = 0; i < h.size(); ++i) {
    while (j < h.size() && h[j] <= h[i] + 0.1) ++j;
    if (j - i >= support) return h[i];
  }
  return h.front();
}

/// Keeps stair points, every point of a stairs region (landings lie at several levels), and
/// the points of each room on its floor level.
std::vector<Sample> on_floor(const std::vector<Sample>& s, const std::vector<RegionSpec>& regions,
                             const std::vector<double>& level, double band) {
  std::vector<Sample> out;
  for (const Sample& x : s) {
    if (!x.fp.stair && regions[x.fp.region].code != 's') {
      const double zf = level[x.fp.region];
      if (std::isnan(zf) || x.fp.p.z() < zf - 0.05 || x.fp.p.z() > zf + band) continue;
    }
    out.push_back(x);
  }
  return out;
}

/// A grid of nodes centred on a rectangle, `sp` apart.
struct Grid {
  Grid(const Vector2d& lo, const Vector2d& hi, double spacing)
      : c(0.5 * (lo + hi)), sp(spacing),
        nx(static_cast<int>(std::floor((hi.x() - lo.x()) / sp)) + 1),
        ny(static_cast<int>(std::floor((hi.y() - lo.y()) / sp)) + 1) {}
  Vector2d node(int i, int j) const { return {c.x() + (i - 0.5 * (nx - 1)) * sp, c.y() + (j - 0.5 * (ny - 1)) * sp}; }
  /// The node nearest q (the grid's edge nodes also take what lies beyond them).
  std::pair<int, int> cell(const Vector2d& q) const {
    const Vector2d d = q - c;
    return {std::clamp(static_cast<int>(std::lround(d.x() / sp + 0.5 * (nx - 1))), 0, nx - 1),
            std::clamp(static_cast<int>(std::lround(d.y() / sp + 0.5 * (ny - 1))), 0, ny - 1)};
  }
  Vector2d c;
  double sp;
  int nx, ny;
};

/// A room's grid: its extent less the generator's 0.5 m margin (a narrow room keeps its middle).
Grid room_grid(const RegionSpec& r, double spacing) {
  const Box b = r.bounds();
  const Vector2d mid = 0.5 * (b.min + b.max).head<2>();
  const Vector2d lo = (b.min.head<2>().array() + 0.5).matrix().cwiseMin(mid);
  const Vector2d hi = (b.max.head<2>().array() - 0.5).matrix().cwiseMax(mid);
  return Grid(lo, hi, spacing);
}

/// Grid snapping: per region (and separately its stairs), the point nearest each node of a
/// grid of the given spacing, one per level of a node's cell.
std::vector<int> thin(const std::vector<Sample>& s, const std::vector<RegionSpec>& regions,
                      const MeshImportConfig& cfg) {
  std::map<std::pair<int, bool>, std::vector<int>> groups;
  for (int i = 0; i < static_cast<int>(s.size()); ++i) groups[{s[i].fp.region, s[i].fp.stair}].push_back(i);
  std::vector<int> rooms, stairs;
  for (const auto& [key, members] : groups) {
    const auto [region, stair] = key;
    Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (int i : members) lo = lo.cwiseMin(s[i].fp.p.head<2>()), hi = hi.cwiseMax(s[i].fp.p.head<2>());
    // Rooms on their own grid, like generated ones; a flight along the extent of its treads.
    const Grid grid = !stair && region >= 0 ? room_grid(regions[region], cfg.grid_spacing)
                                            : Grid(lo, hi, stair ? cfg.stair_spacing : cfg.grid_spacing);
    std::map<std::pair<int, int>, std::vector<int>> cells;
    for (int m : members) cells[grid.cell(s[m].fp.p.head<2>())].push_back(m);
    for (auto& [ij, pts] : cells) {
      std::sort(pts.begin(), pts.end(), [&](int a, int b) { return s[a].fp.p.z() < s[b].fp.p.z(); });
      const Vector2d n = grid.node(ij.first, ij.second);
      for (size_t k = 0; k < pts.size();) {
        size_t e = k + 1;
        // a level: heights without a gap of kLevelGap; on a flight also at most kFlightStep of
        // rise, so winding treads stacked in one cell keep one viewpoint every few treads
        while (e < pts.size() && s[pts[e]].fp.p.z() - s[pts[e - 1]].fp.p.z() <= kLevelGap &&
               (!stair || s[pts[e]].fp.p.z() - s[pts[k]].fp.p.z() <= kFlightStep))
          ++e;
        int best = pts[k];
        for (size_t q = k; q < e; ++q)
          if ((s[pts[q]].fp.p.head<2>() - n).norm() < (s[best].fp.p.head<2>() - n).norm()) best = pts[q];
        (stair ? stairs : rooms).push_back(best);
        k = e;
      }
    }
  }
  // Stair points right next to a room's point add nothing.
  std::vector<int> out = rooms;
  for (int i : stairs) {
    bool near = false;
    for (int r : rooms)
      near = near || ((s[i].fp.p - s[r].fp.p).head<2>().norm() < 0.5 * cfg.stair_spacing &&
                      std::abs(s[i].fp.p.z() - s[r].fp.p.z()) < 0.5);
    if (!near) out.push_back(i);
  }
  return out;
}

/// Candidates of isolated pockets: a few square metres of floor that nothing else reaches, in
/// regions with viewpoints elsewhere — the insides of solids (a landing drawn as a box, a
/// column) or sealed shafts, not places.
std::vector<int> pockets(const std::vector<Isolated>& isolated, const std::vector<int>& chosen,
                         const std::vector<Sample>& s) {
  std::vector<int> out;
  for (const Isolated& iso : isolated) {
    if (iso.reach.size() > kPocketCandidates) continue;
    bool elsewhere = true;
    for (int c : iso.chosen) {
      bool found = false;
      for (int d : chosen)
        found = found || (s[d].fp.region == s[c].fp.region &&
                          std::find(iso.chosen.begin(), iso.chosen.end(), d) == iso.chosen.end());
      elsewhere = elsewhere && found;
    }
    if (elsewhere) out.insert(out.end(), iso.reach.begin(), iso.reach.end());
  }
  return out;
}

}  // namespace

ViewpointPlacement place_viewpoints(const TriangleMesh& mesh, const std::vector<uint8_t>& tri_stair,
                                    const std::vector<RegionSpec>& regions, const MeshImportConfig& cfg) {
  const RayScene scene(mesh, /*skip_passable=*/true);
  Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const RegionSpec& r : regions) {
    const Box b = r.bounds();
    lo = lo.cwiseMin(b.min.head<2>());
    hi = hi.cwiseMax(b.max.head<2>());
  }
  std::vector<Sample> raw;
  long column = 0;
  const FloorProbe probe(scene, tri_stair, regions, cfg);
  probe_box(probe, lo, hi, cfg.lattice, cfg.clearance, column, raw);
  // Stairs probed finer: stairs regions, and the extent of triangles named as stairs.
  {
    Vector3d slo(1e300, 1e300, 1e300), shi(-1e300, -1e300, -1e300);
    for (size_t t = 0; t < tri_stair.size(); ++t)
      if (tri_stair[t])
        for (int c = 0; c < 3; ++c) {
          const Vector3d v = mesh.vertices[mesh.triangles[t][c]].cast<double>();
          slo = slo.cwiseMin(v), shi = shi.cwiseMax(v);
        }
    if (slo.x() <= shi.x()) probe_box(probe, slo.head<2>(), shi.head<2>(), kStairLattice, cfg.clearance, column, raw);
    for (const RegionSpec& r : regions)
      if (r.code == 's') probe_box(probe, r.bounds().min.head<2>(), r.bounds().max.head<2>(), kStairLattice, cfg.clearance, column, raw);
  }
  // The rooms' grid nodes themselves, so that where the floor is free a viewpoint sits right on one.
  for (const RegionSpec& r : regions) {
    if (r.code == 's') continue;
    const Grid g = room_grid(r, cfg.grid_spacing);
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.ny; ++j)
        if (r.contains_xy(g.node(i, j))) probe.column(g.node(i, j).x(), g.node(i, j).y(), column++, cfg.clearance, raw);
  }

  ViewpointPlacement out;
  const int nr = static_cast<int>(regions.size());
  out.region_floor.assign(nr, kNaN);
  for (int r = 0; r < nr; ++r) out.region_floor[r] = floor_level(raw, r);
  std::vector<Sample> kept = on_floor(raw, regions, out.region_floor, cfg.floor_band);

  // Small rooms may fall between lattice columns or lack the full clearance: probe them finely.
  for (int r = 0; r < nr; ++r) {
    if (std::any_of(kept.begin(), kept.end(), [&](const Sample& s) { return s.fp.region == r; })) continue;
    const Box b = regions[r].bounds();
    const double area = (b.max - b.min).head<2>().prod();
    const double step = std::max(0.1, std::sqrt(area / 40000.0));
    std::vector<Sample> fine;
    probe_box(probe, b.min.head<2>(), b.max.head<2>(), step, 0.5 * cfg.clearance, column, fine);
    std::erase_if(fine, [&](const Sample& s) { return s.fp.region != r; });
    out.region_floor[r] = floor_level(fine, r);
    for (const Sample& s : on_floor(fine, regions, out.region_floor, cfg.floor_band)) kept.push_back(s);
  }
  out.candidates = static_cast<int>(kept.size());
  // A flight's level is where it starts: its lowest point.
  for (const Sample& s : kept)
    if (s.fp.region >= 0 && regions[s.fp.region].code == 's')
      out.region_floor[s.fp.region] = std::isnan(out.region_floor[s.fp.region])
                                          ? s.fp.p.z()
                                          : std::min(out.region_floor[s.fp.region], s.fp.p.z());

  std::vector<int> chosen;
  for (int pass = 0;; ++pass) {
    chosen = thin(kept, regions, cfg);
    std::vector<Vector3d> floor;
    for (const Sample& x : kept) floor.push_back(x.fp.p);
    std::vector<Isolated> isolated;
    out.bridges = bridge_viewpoints(scene, floor, cfg.nav, chosen, isolated);
    const std::vector<int> drop = pockets(isolated, chosen, kept);
    if (drop.empty() || pass == 2) break;
    // Without the pockets, their grid cells go to real floor: place again.
    std::vector<char> gone(kept.size(), 0);
    for (int i : drop) gone[i] = 1;
    std::vector<Sample> rest;
    for (size_t i = 0; i < kept.size(); ++i)
      if (!gone[i]) rest.push_back(kept[i]);
    kept = std::move(rest);
    out.pockets += static_cast<int>(drop.size());
  }

  std::sort(chosen.begin(), chosen.end(), [&](int a, int b) {
    const FloorPoint &p = kept[a].fp, &q = kept[b].fp;
    const int ra = p.region < 0 ? nr : p.region, rb = q.region < 0 ? nr : q.region;
    return std::make_tuple(ra, p.p.z(), p.p.x(), p.p.y()) < std::make_tuple(rb, q.p.z(), q.p.x(), q.p.y());
  });
  for (int i : chosen) out.viewpoints.push_back(kept[i].fp);
  return out;
}

}  // namespace toponav::sim
