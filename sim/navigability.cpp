#include "sim/navigability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <queue>

#include "sim/procgen/geometry_builder.h"
#include "sim/ray_scene.h"
#include "sim/rng.h"

namespace toponav::sim {
namespace {

using Eigen::Vector3d;

struct Candidate {
  Vector3d p;     //!< floor point (z = floor height)
  int region;
  bool anchor;    //!< doorway anchors are kept; grid points yield to them
};

/// Distance from point to a box footprint in the plane.
double footprint_distance(const Vector3d& p, const Box& b) {
  const double dx = std::max({b.min.x() - p.x(), 0.0, p.x() - b.max.x()});
  const double dy = std::max({b.min.y() - p.y(), 0.0, p.y() - b.max.y()});
  return std::hypot(dx, dy);
}

}  // namespace

bool hop_free(const RayScene& scene, const Vector3d& a, const Vector3d& c, const NavConfig& cfg) {
  const Vector3d d = c - a;
  const double horiz = std::hypot(d.x(), d.y());
  if (horiz > cfg.max_edge || std::abs(d.z()) > cfg.max_rise || horiz < 1e-6) return false;
  const Vector3d side = Vector3d(-d.y(), d.x(), 0.0) / horiz;
  for (double drop : {0.0, cfg.low_ray_drop})
    for (double off : {-cfg.body_halfwidth, 0.0, cfg.body_halfwidth}) {
      const Vector3d shift = side * off - Vector3d(0, 0, drop);
      if (scene.occluded((a + shift).cast<float>(), (c + shift).cast<float>())) return false;
    }
  return true;
}

namespace {

/// Joins the viewpoints of one room into one hop-connected cluster: bridges gaps left by
/// furniture and doorway anchors with extra points, and drops grid points that stay cut off.
void connect_room(const RayScene& scene, const Building& b, int region, const Box& in,
                  const NavConfig& cfg, std::vector<Candidate>& pts) {
  const Vector3d up(0, 0, cfg.camera_height);
  auto free_spot = [&](const Vector3d& p) {
    if (p.x() < in.min.x() + 0.3 || p.x() > in.max.x() - 0.3 || p.y() < in.min.y() + 0.3 ||
        p.y() > in.max.y() - 0.3)
      return false;
    for (const Object& o : b.objects)
      if (o.region == region && footprint_distance(p, o.box) < 0.3) return false;
    return true;
  };
  for (int iter = 0; iter < 32; ++iter) {
    const int n = static_cast<int>(pts.size());
    std::vector<int> cluster(n, -1);
    int nc = 0;
    for (int s = 0; s < n; ++s) {
      if (cluster[s] >= 0) continue;
      std::vector<int> stack = {s};
      cluster[s] = nc;
      while (!stack.empty()) {
        const int u = stack.back();
        stack.pop_back();
        for (int v = 0; v < n; ++v)
          if (cluster[v] < 0 && hop_free(scene, pts[u].p + up, pts[v].p + up, cfg)) {
            cluster[v] = nc;
            stack.push_back(v);
          }
      }
      ++nc;
    }
    if (nc <= 1) return;
    // closest pair across clusters 0 and any other
    int bi = -1, bj = -1;
    double best = 1e30;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (cluster[i] == 0 && cluster[j] != 0 && (pts[i].p - pts[j].p).norm() < best) {
          best = (pts[i].p - pts[j].p).norm();
          bi = i;
          bj = j;
        }
    const Vector3d a = pts[bi].p, c = pts[bj].p;
    const Vector3d dir = (c - a).normalized(), perp(-dir.y(), dir.x(), 0.0);
    bool bridged = false;
    for (double t : {0.5, 0.35, 0.65})
      for (double off : {0.0, 0.5, -0.5, 1.0, -1.0}) {
        if (bridged) break;
        const Vector3d m = a + t * (c - a) + off * perp;
        if (!free_spot(m)) continue;
        if (hop_free(scene, a + up, m + up, cfg) || hop_free(scene, m + up, c + up, cfg)) {
          pts.push_back({m, region, false});
          bridged = hop_free(scene, a + up, m + up, cfg) && hop_free(scene, m + up, c + up, cfg);
          if (!bridged) pts.pop_back();
        }
      }
    if (bridged) continue;
    // cannot bridge: drop the grid points of the cut-off cluster (keep anchors: a retry of the
    // plan handles a doorway that cannot be reached)
    const int cut = cluster[bj];
    bool has_anchor = false;
    for (int i = 0; i < n; ++i) has_anchor = has_anchor || (cluster[i] == cut && pts[i].anchor);
    if (has_anchor) return;
    std::vector<Candidate> kept;
    for (int i = 0; i < n; ++i)
      if (cluster[i] != cut) kept.push_back(pts[i]);
    pts = kept;
  }
}

void room_candidates(const Layout& L, const Building& b, const LayoutRoom& r, const NavConfig& cfg,
                     const RayScene& scene, std::vector<Candidate>& out_all) {
  std::vector<Candidate> out;
  const Box in = room_interior_box(L, r);
  const double z = in.min.z();
  const double W = in.size().x(), H = in.size().y();
  const bool narrow_x = W < 2.6, narrow_y = H < 2.6;
  std::vector<Candidate> anchors;
  for (const Vector3d& p : doorway_anchors(L, r, cfg)) anchors.push_back({p, r.index, true});
  out.insert(out.end(), anchors.begin(), anchors.end());
  const double margin = 0.5;
  auto count = [&](double len) {
    return std::max(1, static_cast<int>(std::floor((len - 2 * margin) / cfg.grid_spacing)) + 1);
  };
  const int nx = narrow_x ? 1 : count(W), ny = narrow_y ? 1 : count(H);
  const double sx = nx > 1 ? std::min(cfg.grid_spacing, (W - 2 * margin) / (nx - 1)) : 0.0;
  const double sy = ny > 1 ? std::min(cfg.grid_spacing, (H - 2 * margin) / (ny - 1)) : 0.0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const Vector3d p(in.center().x() + (i - 0.5 * (nx - 1)) * sx,
                       in.center().y() + (j - 0.5 * (ny - 1)) * sy, z);
      bool keep = true;
      for (const Candidate& a : anchors) keep = keep && (a.p - p).norm() >= 1.2;
      for (const Object& o : b.objects)
        keep = keep && !(o.region == r.index && footprint_distance(p, o.box) < 0.3);
      if (keep) out.push_back({p, r.index, false});
    }
  connect_room(scene, b, r.index, in, cfg, out);
  out_all.insert(out_all.end(), out.begin(), out.end());
}

void stair_candidates(const StairFlight& fl, std::vector<Candidate>& out) {
  const double yc = 0.5 * (fl.y0 + fl.y1);
  const double run = fl.x_end - fl.x_start;  // signed
  auto tread_z = [&](double x) {
    const double rise = (fl.z_top - fl.z_bottom) / (fl.steps + 1);
    const int i = std::clamp(static_cast<int>((x - fl.x_start) / (run / fl.steps)), 0, fl.steps - 1);
    return fl.z_bottom + (i + 1) * rise;
  };
  const double bottom = fl.x_start - fl.dir() * 0.5, top = fl.x_end + fl.dir() * 0.6;
  out.push_back({{bottom, yc, fl.z_bottom}, fl.room_at(bottom), true});
  for (double t : {0.2, 0.5, 0.8}) {
    const double x = fl.x_start + t * run;
    out.push_back({{x, yc, tread_z(x)}, fl.room_at(x), true});
  }
  out.push_back({{top, yc, fl.z_top}, fl.room_at(top), true});
}

}  // namespace

std::vector<Vector3d> doorway_anchors(const Layout& L, const LayoutRoom& r, const NavConfig& cfg) {
  const Box in = room_interior_box(L, r);
  const double W = in.size().x(), H = in.size().y();
  const bool narrow_x = W < 2.6, narrow_y = H < 2.6;
  auto clampxy = [&](Vector3d p) {
    const double m = 0.35;
    p.x() = narrow_x ? in.center().x() : std::clamp(p.x(), in.min.x() + m, in.max.x() - m);
    p.y() = narrow_y ? in.center().y() : std::clamp(p.y(), in.min.y() + m, in.max.y() - m);
    return p;
  };
  std::vector<Vector3d> anchors;
  for (const Opening& o : L.openings) {
    if (o.kind == Opening::kWindow) continue;
    for (int side = 0; side < 4; ++side) {
      if (!opening_on_side(o, L, r.index, side)) continue;
      const RoomSide rs = room_side(r, side);
      const double s = 0.5 * (std::max(o.s0, rs.s0) + std::min(o.s1, rs.s1));
      const double across = rs.coord + rs.inward * cfg.door_offset;
      Vector3d p = rs.axis == 0 ? Vector3d(across, s, o.z0) : Vector3d(s, across, o.z0);
      p = clampxy(p);
      // Doorways facing each other across a corridor share one viewpoint between them, close
      // enough to both that the hop through either doorway stays clear of its jambs.
      bool merged = false;
      for (Vector3d& a : anchors)
        if (!merged && (a - p).norm() < 0.6) {
          a = 0.5 * (a + p);
          merged = true;
        }
      if (!merged) anchors.push_back(p);
    }
  }
  return anchors;
}

std::string viewpoint_id(const std::string& building_id, int index) {
  char buf[40];
  const uint64_t a = hash64(building_id + "/vp/" + std::to_string(index));
  const uint64_t b = hash64(std::to_string(a) + "/" + building_id);
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(a),
                static_cast<unsigned long long>(b));
  return buf;
}

void compute_navigability(Building& b, const Layout& L, const NavConfig& cfg) {
  std::vector<Candidate> cands;
  {
    const RayScene scene(*b.mesh, /*skip_passable=*/true);
    for (const LayoutRoom& r : L.rooms)
      if (r.code != 's') room_candidates(L, b, r, cfg, scene, cands);
  }
  for (const StairFlight& fl : L.flights) stair_candidates(fl, cands);
  b.camera_height = cfg.camera_height;
  b.nav.viewpoints.clear();
  for (const Candidate& c : cands) {
    Viewpoint vp;
    vp.id = viewpoint_id(b.id, static_cast<int>(b.nav.viewpoints.size()));
    vp.position = c.p + Vector3d(0, 0, cfg.camera_height);
    vp.height = cfg.camera_height;
    vp.region_index = c.region;
    vp.region_code = L.rooms[c.region].code;
    b.nav.viewpoints.push_back(vp);
  }
  link_viewpoints(b, cfg);
}

void link_viewpoints(Building& b, const NavConfig& cfg) {
  NavGraph& g = b.nav;
  g.reset_matrices();
  if (!b.mesh) return;
  const RayScene blocking(*b.mesh, /*skip_passable=*/true);
  const int n = g.size();
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Vector3d a = g.viewpoints[i].position, c = g.viewpoints[j].position;
      const Vector3d d = c - a;
      const bool sight = !blocking.occluded(a.cast<float>(), c.cast<float>());
      g.visible[i][j] = g.visible[j][i] = sight;
      if (!sight || d.norm() > cfg.max_edge + cfg.max_rise) continue;
      g.unobstructed[i][j] = g.unobstructed[j][i] = hop_free(blocking, a, c, cfg);
    }
  }
}

bool navigation_connected(const NavGraph& g) {
  int start = -1, included = 0;
  for (int i = 0; i < g.size(); ++i)
    if (g.viewpoints[i].included) {
      ++included;
      if (start < 0) start = i;
    }
  if (included == 0) return false;
  std::vector<char> seen(g.size(), 0);
  std::queue<int> q;
  q.push(start);
  seen[start] = 1;
  int reached = 1;
  while (!q.empty()) {
    const int u = q.front();
    q.pop();
    for (int v : g.neighbours(u))
      if (!seen[v]) {
        seen[v] = 1;
        ++reached;
        q.push(v);
      }
  }
  return reached == included;
}

bool every_region_has_viewpoint(const Building& b) {
  for (const Region& r : b.regions) {
    bool any = false;
    for (const Viewpoint& v : b.nav.viewpoints) any = any || v.region_index == r.index;
    if (!any) return false;
  }
  return true;
}

}  // namespace toponav::sim
