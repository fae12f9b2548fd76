#include "sim/furniture.h"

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

const RoomFurniture& room_furniture(char code) {
  using F = FurnitureSpec;
  static const std::map<char, RoomFurniture> table = {
      {'a', {{F{"toilet", 0.45, 0.7, 0.8, true}, F{"sink", 0.6, 0.5, 0.9, true}},
             {F{"bathtub", 1.7, 0.75, 0.6, true}, F{"shower", 0.9, 0.9, 2.0, true},
              F{"towel rack", 0.6, 0.2, 1.2, true}}}},
      {'b', {{F{"bed", 1.6, 2.0, 0.55, true}},
             {F{"nightstand", 0.45, 0.45, 0.55, true}, F{"wardrobe", 1.2, 0.6, 2.0, true},
              F{"desk", 1.1, 0.6, 0.75, true}, F{"chair", 0.5, 0.5, 0.9, false}}}},
      {'c', {{F{"shelf", 0.9, 0.45, 1.9, true}}, {F{"clothes rack", 1.0, 0.5, 1.7, true}}}},
      {'d', {{F{"dining table", 1.6, 0.9, 0.75, false}},
             {F{"chair", 0.45, 0.45, 0.9, false}, F{"chair", 0.45, 0.45, 0.9, false},
              F{"cabinet", 1.2, 0.45, 0.9, true}}}},
      {'e', {{F{"bench", 1.1, 0.4, 0.45, true}},
             {F{"coat rack", 0.5, 0.5, 1.8, true}, F{"shoe cabinet", 0.9, 0.35, 1.0, true}}}},
      {'f', {{F{"sofa", 2.0, 0.9, 0.85, true}},
             {F{"tv", 1.2, 0.45, 1.2, true}, F{"armchair", 0.85, 0.85, 0.9, false},
              F{"coffee table", 1.0, 0.6, 0.45, false}}}},
      {'g', {{F{"car", 1.8, 4.2, 1.5, false}},
             {F{"workbench", 1.6, 0.7, 0.9, true}, F{"shelf", 1.0, 0.45, 1.9, true}}}},
      {'h', {{}, {F{"console table", 1.0, 0.35, 0.8, true}, F{"plant", 0.4, 0.4, 1.2, true}}}},
      {'j', {{F{"washing machine", 0.6, 0.6, 0.85, true}},
             {F{"dryer", 0.6, 0.6, 0.85, true}, F{"utility sink", 0.6, 0.5, 0.9, true}}}},
      {'k', {{F{"counter", 2.2, 0.6, 0.9, true}, F{"stove", 0.6, 0.6, 0.9, true},
              F{"fridge", 0.7, 0.7, 1.8, true}},
             {F{"kitchen island", 1.4, 0.8, 0.9, false}}}},
      {'l', {{F{"sofa", 2.2, 0.9, 0.85, true}},
             {F{"armchair", 0.85, 0.85, 0.9, false}, F{"coffee table", 1.1, 0.6, 0.45, false},
              F{"tv", 1.4, 0.45, 1.2, true}, F{"bookshelf", 1.0, 0.35, 1.9, true}}}},
      {'m', {{F{"conference table", 2.4, 1.1, 0.75, false}},
             {F{"chair", 0.5, 0.5, 0.9, false}, F{"whiteboard", 1.6, 0.1, 1.9, true}}}},
      {'n', {{F{"armchair", 0.85, 0.85, 0.9, false}},
             {F{"sofa", 1.8, 0.9, 0.85, true}, F{"coffee table", 0.9, 0.6, 0.45, false}}}},
      {'o', {{F{"desk", 1.4, 0.7, 0.75, true}},
             {F{"office chair", 0.6, 0.6, 1.0, false}, F{"bookshelf", 1.0, 0.35, 1.9, true},
              F{"filing cabinet", 0.5, 0.6, 1.3, true}}}},
      {'p', {{F{"bench", 1.4, 0.5, 0.45, true}},
             {F{"plant", 0.5, 0.5, 1.0, true}, F{"outdoor table", 1.0, 1.0, 0.72, false}}}},
      {'r', {{F{"pool table", 2.4, 1.3, 0.8, false}}, {F{"sofa", 2.0, 0.9, 0.85, true}}}},
      {'s', {{}, {}}},
      {'t', {{F{"toilet", 0.45, 0.7, 0.8, true}}, {F{"sink", 0.5, 0.4, 0.9, true}}}},
      {'u', {{F{"water heater", 0.6, 0.6, 1.6, true}}, {F{"shelf", 0.9, 0.45, 1.9, true}}}},
      {'v', {{F{"tv", 2.0, 0.4, 1.5, true}, F{"sofa", 2.4, 0.9, 0.9, false}}, {}}},
      {'w', {{F{"treadmill", 0.8, 1.8, 1.3, true}},
             {F{"weight bench", 1.3, 0.5, 0.5, false}, F{"rack", 1.2, 0.5, 1.5, true}}}},
      {'y', {{F{"chair", 0.5, 0.5, 0.9, false}}, {F{"plant", 0.5, 0.5, 1.0, true}}}},
      {'z', {{F{"cabinet", 1.0, 0.5, 1.0, true}}, {F{"chair", 0.5, 0.5, 0.9, false}}}},
      {'S', {{F{"sauna bench", 1.8, 0.6, 0.9, true}}, {F{"hot tub", 1.8, 1.8, 0.8, false}}}},
      {'B', {{F{"bar counter", 2.2, 0.6, 1.1, true}}, {F{"stool", 0.4, 0.4, 0.75, false}}}},
  };
  static const RoomFurniture empty;
  auto it = table.find(code);
  return it == table.end() ? empty : it->second;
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
          o.z1 = z + 2.1;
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

void place_furniture(Layout& L, Rng& rng) {
  for (const LayoutRoom& r : L.rooms) {
    if (r.code == 's') continue;
    const Rect in = interior(L, r);
    std::vector<Rect> blocked = door_clearances(L, r.index);
    for (const Eigen::Vector3d& a : doorway_anchors(L, r))  // viewpoints will stand there
      blocked.push_back({a.x() - 0.45, a.y() - 0.45, a.x() + 0.45, a.y() + 0.45});
    const RoomFurniture& rf = room_furniture(r.code);
    std::vector<const FurnitureSpec*> items;
    for (const auto& f : rf.required) items.push_back(&f);
    for (const auto& f : rf.optional)
      if (rng.chance(0.6)) items.push_back(&f);
    const double z = L.floor_z(r.floor);
    for (const FurnitureSpec* f : items) {
      for (int attempt = 0; attempt < 30; ++attempt) {
        Rect box;
        if (f->against_wall) {
          const int side = rng.range(0, 3);
          const bool along_x = side >= 2;  // walls y = const run along x
          const double w = f->w, d = f->d;
          const double span = along_x ? in.w() : in.h();
          if (span < w + 0.05 || (along_x ? in.h() : in.w()) < d + 0.6) continue;
          const double s = rng.uniform(along_x ? in.x0 : in.y0, (along_x ? in.x1 : in.y1) - w);
          if (side == 0) box = {in.x0, s, in.x0 + d, s + w};
          if (side == 1) box = {in.x1 - d, s, in.x1, s + w};
          if (side == 2) box = {s, in.y0, s + w, in.y0 + d};
          if (side == 3) box = {s, in.y1 - d, s + w, in.y1};
        } else {
          const bool rot = rng.chance(0.5);
          const double w = rot ? f->d : f->w, d = rot ? f->w : f->d;
          if (in.w() < w + 1.0 || in.h() < d + 1.0) continue;
          const double cx = in.cx() + rng.uniform(-0.25, 0.25) * (in.w() - w);
          const double cy = in.cy() + rng.uniform(-0.25, 0.25) * (in.h() - d);
          box = {cx - 0.5 * w, cy - 0.5 * d, cx + 0.5 * w, cy + 0.5 * d};
        }
        bool ok = box.x0 >= in.x0 - 1e-9 && box.x1 <= in.x1 + 1e-9 && box.y0 >= in.y0 - 1e-9 &&
                  box.y1 <= in.y1 + 1e-9;
        for (const Rect& b : blocked) ok = ok && !overlaps(box, b, 0.05);
        if (!ok) continue;
        Object obj;
        obj.id = static_cast<int>(L.objects.size());
        obj.cls = f->cls;
        obj.region = r.index;
        obj.box.min = {box.x0, box.y0, z};
        obj.box.max = {box.x1, box.y1, z + f->h};
        L.objects.push_back(obj);
        blocked.push_back(box);
        break;
      }
    }
  }
}

}  // namespace toponav::sim
