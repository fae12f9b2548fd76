#include "sim/furniture/placement.h"

#include "sim/furniture/library.h"
#include "sim/navigability.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace toponav::sim {
namespace {

bool overlaps(const Rect& a, const Rect& b, double margin = 0.0) {
  return a.x0 < b.x1 + margin && b.x0 < a.x1 + margin && a.y0 < b.y1 + margin && b.y0 < a.y1 + margin;
}

Rect interior(const Layout& L, const LayoutRoom& r) {
  const double h = 0.5 * L.wall;
  return {r.rect.x0 + h, r.rect.y0 + h, r.rect.x1 - h, r.rect.y1 - h};
}

}  // namespace

RoomFurniture room_furniture(const FurnitureTable& t, char code) {
  auto spec = [&](const std::string& cls) {
    const FurnitureClass& c = t.get_class(cls);
    return FurnitureSpec{cls, c.box.x(), c.box.y(), c.box.z(), c.against_wall};
  };
  RoomFurniture rf;
  const RoomProgram& program = t.room(code);
  for (const auto& cls : program.required) rf.required.push_back(spec(cls));
  for (const auto& cls : program.optional) rf.optional.push_back(spec(cls));
  return rf;
}

void add_windows(Layout& L, Rng& rng) {
  for (const LayoutRoom& r : L.rooms) {
    if (r.outdoor || r.code == 's') continue;
    for (int side = 0; side < 4; ++side) {
      for (const auto& [a, b] : exterior_intervals(L, r.index, side)) {
        const double len = b - a;
        if (len < 1.5 || !rng.chance(0.8)) continue;
        const bool small = r.code == 'a' || r.code == 't' || r.code == 'c';
        const int n = (len > 5.0 && !small) ? 2 : 1;
        const double w = small ? 0.6 : std::min(len - 0.8, rng.uniform(1.0, 1.6));
        const RoomSide rs = room_side(r, side);
        for (int i = 0; i < n; ++i) {
          const double c = a + len * (i + 0.5) / n;
          Opening o;
          o.kind = Opening::kWindow;
          o.room_a = r.index;
          o.room_b = -1;
          o.axis = rs.axis;
          o.coord = rs.coord;
          o.s0 = c - 0.5 * w;
          o.s1 = c + 0.5 * w;
          const double z = L.floor_z(r.floor);
          o.z0 = z + (small ? 1.3 : 0.9);
          o.z1 = z + kDoorHeight;  // window tops line up with the doors
          L.openings.push_back(o);
        }
      }
    }
  }
}

std::vector<Rect> door_clearances(const Layout& L, int room, double depth) {
  std::vector<Rect> out;
  const LayoutRoom& r = L.rooms[room];
  for (const Opening& o : L.openings) {
    if (o.kind == Opening::kWindow) continue;
    for (int side = 0; side < 4; ++side) {
      if (!opening_on_side(o, L, room, side)) continue;
      const RoomSide rs = room_side(r, side);
      const double a = o.s0 - 0.3, b = o.s1 + 0.3;
      const double c0 = rs.coord, c1 = rs.coord + rs.inward * depth;
      if (rs.axis == 0)
        out.push_back({std::min(c0, c1), a, std::max(c0, c1), b});
      else
        out.push_back({a, std::min(c0, c1), b, std::max(c0, c1)});
    }
  }
  return out;
}

namespace {

/// What one item is drawn with: models side by side (none = the class's box) and its size.
struct Piece {
  std::vector<std::string> models;
  double w = 0, d = 0, h = 0;  //!< m: width along its front, depth, height
  double elevation = 0;        //!< m above the floor
};

Piece box_piece(const FurnitureClass& c) {
  return {{}, c.box.x(), c.box.y(), c.box.z(), 0.0};
}

Piece model_piece(const std::vector<std::string>& ids, const FurnitureLibrary& lib) {
  Piece p;
  p.models = ids;
  double lo = 1e30, hi = -1e30;
  for (const std::string& id : ids) {
    const FurnitureModel* m = lib.find(id);
    p.w += m->width;
    p.d = std::max(p.d, m->depth);
    lo = std::min(lo, m->elevation);
    hi = std::max(hi, m->elevation + m->height);
  }
  p.elevation = lo;
  p.h = hi - lo;
  return p;
}

/// A footprint and the heading its front faces.
struct Spot {
  Rect r;
  double heading;
};

/// Positions `step` apart from lo to hi, both ends included.
std::vector<double> steps(double lo, double hi, double step = 0.1) {
  if (hi < lo) return {};
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / step)));
  std::vector<double> out;
  for (int i = 0; i <= n; ++i) out.push_back(lo + (hi - lo) * i / n);
  return out;
}

/// How much floor the placement keeps free. A must-have that fits nowhere under the normal rules
/// (small rooms with three or four doors) tries tighter ones, which still keep the strip from each
/// door to its viewpoint free and every doorway viewpoint 0.3 m from furniture (where
/// navigability puts viewpoints; its rays pass 0.2 m either side).
struct Rules {
  double clearance;  //!< m of floor kept free in front of a door
  double anchor;     //!< m, half the side of the square kept free around a doorway viewpoint
  double walkway;    //!< m left in front of a wall piece
};
constexpr Rules kNormal{1.1, 0.45, 0.6};
constexpr Rules kTight{0.75, 0.35, 0.45};
constexpr Rules kMinimal{0.7, 0.3, 0.3};  // the door-to-viewpoint strip and the viewpoint's 0.3 m

/// Floor that must stay free in a room under `rules`.
std::vector<Rect> keep_free(const Layout& L, const LayoutRoom& r, const Rules& rules) {
  std::vector<Rect> out = door_clearances(L, r.index, rules.clearance);
  for (const Eigen::Vector3d& a : doorway_anchors(L, r))  // viewpoints will stand there
    out.push_back({a.x() - rules.anchor, a.y() - rules.anchor, a.x() + rules.anchor, a.y() + rules.anchor});
  return out;
}

/// Every spot with the piece's back against a wall (a walkway left in front).
std::vector<Spot> wall_spots(const Rect& in, double w, double d, double walkway) {
  std::vector<Spot> out;
  const double headings[4] = {0.5 * M_PI, 1.5 * M_PI, 0.0, M_PI};  // facing away from x0, x1, y0, y1
  for (int side = 0; side < 4; ++side) {
    const bool along_x = side >= 2;  // walls y = const run along x
    const double span = along_x ? in.w() : in.h();
    if (span < w + 0.05 || (along_x ? in.h() : in.w()) < d + walkway) continue;
    for (double s : steps(along_x ? in.x0 : in.y0, (along_x ? in.x1 : in.y1) - w)) {
      Rect box;
      if (side == 0) box = {in.x0, s, in.x0 + d, s + w};
      if (side == 1) box = {in.x1 - d, s, in.x1, s + w};
      if (side == 2) box = {s, in.y0, s + w, in.y0 + d};
      if (side == 3) box = {s, in.y1 - d, s + w, in.y1};
      out.push_back({box, headings[side]});
    }
  }
  return out;
}

/// Free-standing spots near the centre (half a metre clear around), in four headings.
std::vector<Spot> centre_spots(const Rect& in, double w, double d) {
  std::vector<Spot> out;
  for (int quarter = 0; quarter < 4; ++quarter) {
    const double ww = quarter % 2 ? d : w, dd = quarter % 2 ? w : d;
    if (in.w() < ww + 1.0 || in.h() < dd + 1.0) continue;
    const double sx = 0.25 * (in.w() - ww), sy = 0.25 * (in.h() - dd);
    for (double cx : steps(in.cx() - sx, in.cx() + sx))
      for (double cy : steps(in.cy() - sy, in.cy() + sy))
        out.push_back({{cx - 0.5 * ww, cy - 0.5 * dd, cx + 0.5 * ww, cy + 0.5 * dd}, quarter * 0.5 * M_PI});
  }
  return out;
}

/// The spots of a piece that stay inside the room and clear of everything blocked.
std::vector<Spot> free_spots(const Rect& in, const std::vector<Rect>& blocked, const Piece& p, bool against_wall,
                             const Rules& rules) {
  std::vector<Spot> cands = against_wall ? wall_spots(in, p.w, p.d, rules.walkway) : centre_spots(in, p.w, p.d);
  if (!against_wall && &rules != &kNormal) {  // a free-standing must-have may stand by a wall too
    const std::vector<Spot> more = wall_spots(in, p.w, p.d, rules.walkway);
    cands.insert(cands.end(), more.begin(), more.end());
  }
  std::vector<Spot> out;
  for (const Spot& s : cands) {
    bool ok = s.r.x0 >= in.x0 - 1e-9 && s.r.x1 <= in.x1 + 1e-9 && s.r.y0 >= in.y0 - 1e-9 && s.r.y1 <= in.y1 + 1e-9;
    for (const Rect& b : blocked) ok = ok && !overlaps(s.r, b, 0.05);
    if (ok) out.push_back(s);
  }
  return out;
}

}  // namespace

void place_furniture(Layout& L, Rng& rng, const FurnitureLibrary& lib) {
  const FurnitureTable& table = lib.table();
  for (const LayoutRoom& r : L.rooms) {
    if (r.code == 's') continue;
    const Rect in = interior(L, r);
    const std::vector<Rect> normal_free = keep_free(L, r, kNormal), tight_free = keep_free(L, r, kTight),
                            minimal_free = keep_free(L, r, kMinimal);
    std::vector<Rect> placed;
    const RoomProgram& program = table.room(r.code);
    std::vector<std::pair<std::string, bool>> items;  // class, required
    for (const auto& cls : program.required) items.push_back({cls, true});
    for (const auto& cls : program.optional)
      if (rng.chance(0.6)) items.push_back({cls, false});
    const double z = L.floor_z(r.floor);
    for (const auto& [cls, required] : items) {
      const FurnitureClass& c = table.get_class(cls);
      const auto variants = lib.available_variants(cls);
      std::vector<Piece> tries;
      if (variants.empty()) {  // no catalogue: boxes, a smaller one for a must-have that does not fit
        tries.push_back(box_piece(c));
        for (double shrink : {0.7, 0.5}) {
          if (!required) break;
          Piece small = box_piece(c);
          small.w *= shrink;
          small.d *= shrink;
          tries.push_back(small);
        }
      } else {
        const int pick = rng.range(0, static_cast<int>(variants.size()) - 1);
        tries.push_back(model_piece(*variants[static_cast<size_t>(pick)], lib));
        if (required) {  // a must-have that does not fit as drawn: the others, smaller first
          std::vector<Piece> rest;
          for (size_t v = 0; v < variants.size(); ++v)
            if (static_cast<int>(v) != pick) rest.push_back(model_piece(*variants[v], lib));
          for (const auto* v : lib.available_variants(cls, /*fallback=*/true)) rest.push_back(model_piece(*v, lib));
          std::stable_sort(rest.begin(), rest.end(), [](const Piece& a, const Piece& b) { return a.w * a.d < b.w * b.d; });
          tries.insert(tries.end(), rest.begin(), rest.end());
        }
      }
      std::vector<Spot> spots;
      const Piece* chosen = nullptr;
      for (const Rules* rules : {&kNormal, &kTight, &kMinimal}) {
        if (rules != &kNormal && !required) break;
        std::vector<Rect> blocked = rules == &kNormal ? normal_free : rules == &kTight ? tight_free : minimal_free;
        blocked.insert(blocked.end(), placed.begin(), placed.end());
        for (const Piece& p : tries) {
          spots = free_spots(in, blocked, p, c.against_wall, *rules);
          if (!spots.empty()) {
            chosen = &p;
            break;
          }
        }
        if (chosen) break;
      }
      if (chosen) {
        const Piece& p = *chosen;
        const Spot& s = spots[static_cast<size_t>(rng.range(0, static_cast<int>(spots.size()) - 1))];
        Object obj;
        obj.id = static_cast<int>(L.objects.size());
        obj.cls = cls;
        obj.region = r.index;
        obj.box.min = {s.r.x0, s.r.y0, z + p.elevation};
        obj.box.max = {s.r.x1, s.r.y1, z + p.elevation + p.h};
        obj.models = p.models;
        obj.heading = s.heading;
        L.objects.push_back(obj);
        placed.push_back(s.r);
      }
    }
  }
}

bool has_minimum_furniture(const Layout& L, const FurnitureTable& table) {
  for (const LayoutRoom& r : L.rooms)
    for (const auto& group : table.room(r.code).minimum) {
      bool found = false;
      for (const Object& o : L.objects)
        found = found || (o.region == r.index && std::find(group.begin(), group.end(), o.cls) != group.end());
      if (!found) return false;
    }
  return true;
}

std::vector<std::pair<const FurnitureModel*, Eigen::Affine3f>> object_model_placements(
    const Object& o, const FurnitureLibrary& lib) {
  std::vector<std::pair<const FurnitureModel*, Eigen::Affine3f>> out;
  std::vector<const FurnitureModel*> parts;
  for (const std::string& id : o.models) {
    const FurnitureModel* m = lib.find(id);
    if (!m) return {};
    parts.push_back(m);
  }
  double W = 0, D = 0, base = 1e30;
  for (const FurnitureModel* m : parts) {
    W += m->width;
    D = std::max(D, m->depth);
    base = std::min(base, m->elevation);
  }
  // Object frame: origin at the box's floor-level centre, x along its width, front +y.
  const Eigen::Vector3d c = o.box.center();
  const Eigen::Affine3f world_T_object =
      Eigen::Translation3f(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(o.box.min.z())) *
      Eigen::AngleAxisf(static_cast<float>(-o.heading), Eigen::Vector3f::UnitZ());  // heading is clockwise
  double x = -0.5 * W;
  for (const FurnitureModel* m : parts) {
    // parts stand side by side, backs aligned (against the wall), on the object's base
    const Eigen::Vector3f at(static_cast<float>(x + 0.5 * m->width), static_cast<float>(-0.5 * D + 0.5 * m->depth),
                             static_cast<float>(m->elevation - base));
    const Eigen::Vector3f size(static_cast<float>(m->width), static_cast<float>(m->depth), static_cast<float>(m->height));
    out.push_back({m, world_T_object * Eigen::Translation3f(at) * Eigen::Scaling(size)});
    x += m->width;
  }
  return out;
}

}  // namespace toponav::sim
