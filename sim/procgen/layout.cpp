#include "sim/procgen/layout.h"

#include <algorithm>
#include <cmath>

namespace toponav::sim {

int add_room(Layout& L, char code, int floor, const Rect& rect, int top_floor) {
  LayoutRoom room;
  room.index = static_cast<int>(L.rooms.size());
  room.code = code;
  room.floor = floor;
  room.top_floor = top_floor < 0 ? floor : top_floor;
  room.rect = rect;
  room.outdoor = code == 'p' || code == 'y' || code == 'x';
  L.rooms.push_back(room);
  return room.index;
}

void add_opening(Layout& L, Opening::Kind kind, int room_a, int room_b, const WallSpan& at, double z0, double z1) {
  Opening o;
  o.kind = kind;
  o.room_a = room_a;
  o.room_b = room_b;
  o.axis = at.axis;
  o.coord = at.coord;
  o.s0 = at.s0;
  o.s1 = at.s1;
  o.z0 = z0;
  o.z1 = z1;
  L.openings.push_back(o);
}

void add_door(Layout& L, int room_a, int room_b, const WallSpan& at, double z_floor) {
  add_opening(L, Opening::kDoor, room_a, room_b, at, z_floor, z_floor + kDoorHeight);
}

RoomSide room_side(const LayoutRoom& r, int side) {
  const Rect& q = r.rect;
  switch (side) {
    case 0: return {0, q.x0, q.y0, q.y1, +1};
    case 1: return {0, q.x1, q.y0, q.y1, -1};
    case 2: return {1, q.y0, q.x0, q.x1, +1};
    default: return {1, q.y1, q.x0, q.x1, -1};
  }
}

std::vector<std::pair<double, double>> exterior_intervals(const Layout& L, int room, int side) {
  const LayoutRoom& r = L.rooms[room];
  const RoomSide rs = room_side(r, side);
  std::vector<std::pair<double, double>> covered;
  for (const LayoutRoom& o : L.rooms) {
    if (o.index == room) continue;
    if (o.top_floor < r.floor || o.floor > r.top_floor) continue;
    const RoomSide os = room_side(o, side ^ 1);  // the facing side of the other room
    if (std::abs(os.coord - rs.coord) > 1e-6) continue;
    const double a = std::max(rs.s0, os.s0), b = std::min(rs.s1, os.s1);
    if (b > a + 1e-6) covered.push_back({a, b});
  }
  std::sort(covered.begin(), covered.end());
  std::vector<std::pair<double, double>> out;
  double cur = rs.s0;
  for (const auto& [a, b] : covered) {
    if (a > cur + 1e-6) out.push_back({cur, a});
    cur = std::max(cur, b);
  }
  if (rs.s1 > cur + 1e-6) out.push_back({cur, rs.s1});
  return out;
}

bool opening_on_side(const Opening& o, const Layout& L, int room, int side) {
  if (o.room_a != room && o.room_b != room) return false;
  const RoomSide rs = room_side(L.rooms[room], side);
  if (o.axis != rs.axis || std::abs(o.coord - rs.coord) > 1e-6) return false;
  return o.s1 > rs.s0 + 1e-6 && o.s0 < rs.s1 - 1e-6;
}

}  // namespace toponav::sim
