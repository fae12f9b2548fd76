#include "sim/layout_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "sim/error.h"
#include "sim/furniture.h"
#include "sim/geometry_builder.h"
#include "sim/navigability.h"
#include "sim/rng.h"

namespace toponav::sim {
namespace {

// ---- the room program ------------------------------------------------------------------------
//
// A floor is a corridor (split into several hallway regions) with a row of slots on each side.
// A slot holds a primary room with a door to the corridor, or a "side" room whose door leads to
// the neighbouring slot's primary instead. A primary may have one or two "back" rooms carved from
// the far end of its slot, entered through it. Weights below were tuned (docs/layout.md) so that
// the written room graphs reproduce the real MP3D statistics measured by `toponav stats`.

struct TypeWeight {
  char code;
  double weight;
};

// Primary rooms off a corridor: roughly the real (h, X) adjacency counts.
const std::vector<TypeWeight> kPrimaryWeights = {
    {'b', 120}, {'a', 62}, {'o', 50}, {'z', 40}, {'l', 22}, {'d', 14}, {'k', 18},
    {'n', 24},  {'c', 12}, {'f', 18}, {'j', 14}, {'S', 14}, {'m', 15}, {'w', 7},
    {'t', 8},   {'u', 7},  {'v', 7},  {'r', 7},  {'g', 6},  {'e', 6},
};

enum class Place { kBack, kSide };

struct ChildRule {
  char parent;
  char child;
  double p;
  Place place;
  int floors;  //!< bit 0: ground floor allowed, bit 1: upper floors allowed
};

// Rooms entered through another room: the real non-hallway pairs (a-b, b-c, d-k, d-l, ...).
const std::vector<ChildRule> kChildRules = {
    {'b', 'a', 0.50, Place::kBack, 3}, {'b', 'c', 0.42, Place::kBack, 3},
    {'b', 'y', 0.22, Place::kBack, 2}, {'b', 'p', 0.10, Place::kBack, 1},
    {'a', 't', 0.14, Place::kBack, 3}, {'a', 'c', 0.16, Place::kBack, 3},
    {'k', 'd', 0.45, Place::kSide, 3}, {'k', 'f', 0.25, Place::kSide, 3},
    {'k', 'j', 0.12, Place::kBack, 3}, {'k', 'p', 0.12, Place::kBack, 1},
    {'d', 'l', 0.45, Place::kSide, 3}, {'l', 'p', 0.40, Place::kBack, 1},
    {'l', 'y', 0.25, Place::kBack, 2}, {'e', 'p', 0.70, Place::kBack, 1},
    {'e', 'l', 0.30, Place::kSide, 3}, {'e', 'c', 0.15, Place::kBack, 3},
    {'f', 'p', 0.20, Place::kBack, 1}, {'o', 'c', 0.15, Place::kBack, 3},
    {'o', 'a', 0.10, Place::kBack, 3}, {'S', 'a', 0.35, Place::kBack, 3},
    {'g', 'j', 0.30, Place::kSide, 1}, {'j', 'u', 0.20, Place::kBack, 3},
    {'n', 'y', 0.20, Place::kBack, 2}, {'n', 'p', 0.15, Place::kBack, 1},
    {'z', 'c', 0.10, Place::kBack, 3}, {'p', 'p', 0.35, Place::kBack, 1},
    {'m', 'o', 0.10, Place::kSide, 3}, {'w', 'a', 0.15, Place::kBack, 3},
};

// Extra doors between rooms that happen to be neighbours (probability per unordered pair).
double side_door_probability(char a, char b) {
  if (a > b) std::swap(a, b);
  static const std::map<std::pair<char, char>, double> p = {
      {{'a', 'b'}, 0.5}, {{'d', 'k'}, 0.8}, {{'d', 'l'}, 0.7}, {{'k', 'l'}, 0.5},
      {{'f', 'k'}, 0.6}, {{'e', 'l'}, 0.5}, {{'b', 'c'}, 0.4}, {{'f', 'l'}, 0.3},
      {{'d', 'f'}, 0.4}, {{'a', 'c'}, 0.3}, {{'e', 'k'}, 0.3}, {{'l', 'n'}, 0.3},
      {{'p', 'p'}, 0.8}, {{'b', 'o'}, 0.1}, {{'a', 't'}, 0.3},
  };
  auto it = p.find({a, b});
  return it == p.end() ? 0.03 : it->second;
}

struct Size {
  double lo, hi;
};

Size slot_width(char c) {
  switch (c) {
    case 'a': return {2.2, 3.0};
    case 'b': return {3.4, 4.6};
    case 'c': return {1.5, 2.2};
    case 'd': return {3.2, 4.4};
    case 'e': return {2.4, 3.4};
    case 'f': return {4.0, 5.4};
    case 'g': return {5.0, 6.0};
    case 'j': return {2.2, 3.0};
    case 'k': return {3.4, 4.6};
    case 'l': return {4.2, 6.0};
    case 'm': return {4.0, 5.6};
    case 'n': return {3.6, 5.0};
    case 'o': return {2.8, 3.8};
    case 'p': return {3.0, 4.5};
    case 'r': return {4.2, 5.4};
    case 'S': return {2.6, 3.4};
    case 't': return {1.6, 2.0};
    case 'u': return {1.8, 2.6};
    case 'v': return {4.0, 5.0};
    case 'w': return {3.6, 5.0};
    case 'y': return {2.6, 4.0};
    default: return {2.6, 4.0};
  }
}

bool is_outdoor(char c) { return c == 'p' || c == 'y' || c == 'x'; }

/// One room of a slot's program.
struct ProgRoom {
  char code;
  Place place = Place::kBack;
};

/// A slot: primary (or side room) plus back rooms.
struct Slot {
  char primary = 'z';
  bool side = false;            //!< door to the previous slot's primary instead of the corridor
  std::vector<char> back;       //!< 0–2 rooms in the back strip
  double width = 3.0;           //!< along the corridor, m
  bool stair = false;           //!< the stair slot (flight to the floor above)
  bool well = false;            //!< upper half of the flight from the floor below
  int stair_split = 0;          //!< stair slot made of two regions
};

/// Number of rooms a slot contributes.
int slot_rooms(const Slot& s) {
  if (s.well) return 0;
  if (s.stair) return s.stair_split ? 2 : 1;
  return 1 + static_cast<int>(s.back.size());
}

double normal(Rng& rng) {
  const double u1 = std::max(1e-12, rng.uniform()), u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

char draw_primary(Rng& rng, int floor) {
  std::vector<double> w;
  for (const auto& t : kPrimaryWeights) {
    double x = t.weight;
    if (floor > 0 && (t.code == 'g' || t.code == 'e')) x = 0.0;  // garages and entries on the ground
    if (floor == 0 && t.code == 'b') x *= 0.6;                   // bedrooms mostly upstairs
    w.push_back(x);
  }
  return kPrimaryWeights[rng.weighted(w)].code;
}

/// Appends the children of `parent` (side rooms become their own slots after `slots.back()`).
void add_children(Rng& rng, int floor, std::vector<Slot>& slots, int& budget) {
  const char parent = slots.back().primary;
  const int bit = floor == 0 ? 1 : 2;
  std::vector<Slot> sides;
  for (const ChildRule& r : kChildRules) {
    if (r.parent != parent || !(r.floors & bit) || budget <= 0) continue;
    if (!rng.chance(r.p)) continue;
    if (r.place == Place::kBack) {
      if (slots.back().back.size() >= 2) continue;
      slots.back().back.push_back(r.child);
    } else {
      if (!sides.empty()) continue;
      Slot s;
      s.primary = r.child;
      s.side = true;
      sides.push_back(s);
    }
    --budget;
  }
  for (Slot& s : sides) {
    slots.push_back(s);
    // a side room may have back rooms of its own (a living room with a porch behind it)
    int b2 = budget;
    for (const ChildRule& r : kChildRules)
      if (r.parent == s.primary && r.place == Place::kBack && (r.floors & bit) && b2 > 0 &&
          slots.back().back.empty() && rng.chance(r.p)) {
        slots.back().back.push_back(r.child);
        --b2;
      }
    budget = b2;
  }
}

/// Draws the program of one side of one floor: slots until `rooms` rooms are placed.
std::vector<Slot> draw_side(Rng& rng, int floor, int rooms, bool ground_cluster) {
  std::vector<Slot> slots;
  int budget = rooms;
  auto push_primary = [&](char c) {
    Slot s;
    s.primary = c;
    slots.push_back(s);
    --budget;
    add_children(rng, floor, slots, budget);
  };
  if (ground_cluster) {
    // The ground floor's social cluster: entry, kitchen with dining/family/living around it.
    if (rng.chance(0.85)) push_primary('e');
    if (rng.chance(0.85)) push_primary('k');
    if (rng.chance(0.55)) push_primary(rng.chance(0.5) ? 'l' : 'f');
    if (rng.chance(0.35)) push_primary('d');
  }
  while (budget > 0) push_primary(draw_primary(rng, floor));
  return slots;
}

// ---- realisation ---------------------------------------------------------------------------

constexpr double kStairSlotWidth = 6.2;   // bottom landing 1.0 + run 4.0 + top landing 1.2, m
constexpr double kStairBand = 1.4;        // flight width, m

struct SideGeom {
  int sign = 1;          //!< +1 north (y > corridor), -1 south
  double depth = 5.0;    //!< m
};

}  // namespace

int default_split_count(const std::string& split) {
  if (split == "train") return 61;
  if (split == "val") return 11;
  if (split == "test") return 18;
  throw Error("--split", "unknown split '" + split + "' (train|val|test)");
}

std::string generated_building_id(const std::string& split, uint64_t seed, int k) {
  static const char* alphabet = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
  uint64_t h = hash64(split + "/" + std::to_string(seed) + "/" + std::to_string(k));
  // The split letter leads the id, so splits never share a building.
  std::string id(1, split.empty() ? 'x' : split[0]);
  for (int i = 0; i < 10; ++i) {
    id += alphabet[h % 62];
    h /= 62;
    if (i == 4) h = hash64(id + std::to_string(k));
  }
  return id;
}

Layout generate_layout(const std::string& split, uint64_t seed, int k, int attempt) {
  default_split_count(split);  // validates the split
  Rng rng(hash64("layout/" + split + "/" + std::to_string(seed) + "/" + std::to_string(k) + "/" +
                 std::to_string(attempt)));
  Layout L;
  L.id = generated_building_id(split, seed, k);

  // Size: rooms per building roughly log-normal around the real median (~19), 1–3 floors.
  const int target = std::clamp(static_cast<int>(std::lround(std::exp(std::log(18.0) + 0.55 * normal(rng)))), 5, 64);
  const double fr = rng.uniform();
  L.num_floors = target < 9 ? 1 : (fr < 0.30 ? 1 : (fr < 0.78 ? 2 : 3));
  if (target > 40 && L.num_floors == 1) L.num_floors = 2;
  const double corridor_w = rng.uniform(1.6, 2.2);

  // Per floor: hallway segments + slots on both sides.
  struct FloorProg {
    std::vector<Slot> side[2];  // 0: north, 1: south
    int halls = 1;
  };
  std::vector<FloorProg> prog(L.num_floors);
  const int stairs_total = L.num_floors - 1;
  int remaining = target - 2 * stairs_total;
  for (int f = 0; f < L.num_floors; ++f) {
    FloorProg& fp = prog[f];
    const int share = std::max(2, remaining / (L.num_floors - f));
    remaining -= share;
    fp.halls = std::clamp(static_cast<int>(std::lround(share / 5.5 + rng.uniform(-0.5, 0.5))), 1, 6);
    int rooms = std::max(1, share - fp.halls);
    // Stair slots at the start of a side: flight f→f+1 on side f % 2, its well on floor f+1.
    for (int s = 0; s < 2; ++s) {
      if (f < L.num_floors - 1 && s == f % 2) {
        Slot st;
        st.stair = true;
        st.width = kStairSlotWidth;
        st.stair_split = rng.chance(0.35) ? 1 : 0;
        fp.side[s].push_back(st);
      } else if (f > 0 && s == (f - 1) % 2) {
        Slot w;
        w.well = true;
        w.width = kStairSlotWidth;
        fp.side[s].push_back(w);
      }
    }
    const int north = rooms / 2 + (rooms % 2 ? rng.range(0, 1) : 0);
    for (int s = 0; s < 2; ++s) {
      auto more = draw_side(rng, f, s == 0 ? north : rooms - north, f == 0 && s == 0);
      fp.side[s].insert(fp.side[s].end(), more.begin(), more.end());
    }
  }
  // Widths; each floor's corridor is as long as its longer side. A much shorter side gets
  // extra rooms rather than absurdly wide ones.
  auto side_sum = [](const std::vector<Slot>& side) {
    double sum = 0.0;
    for (const Slot& sl : side) sum += sl.width;
    return sum;
  };
  std::vector<double> floor_length(L.num_floors);
  for (int f = 0; f < L.num_floors; ++f) {
    auto& fp = prog[f];
    for (auto& side : fp.side)
      for (Slot& sl : side)
        if (!sl.stair && !sl.well) {
          const Size sz = slot_width(sl.primary);
          sl.width = rng.uniform(sz.lo, sz.hi);
        }
    double length = std::max({side_sum(fp.side[0]), side_sum(fp.side[1]), kStairSlotWidth + 3.0});
    for (auto& side : fp.side) {
      while (side_sum(side) < length / 1.3) {
        Slot extra;
        extra.primary = draw_primary(rng, f);
        const Size sz = slot_width(extra.primary);
        extra.width = rng.uniform(sz.lo, sz.hi);
        side.push_back(extra);
      }
      length = std::max(length, side_sum(side));
    }
    floor_length[f] = length;
  }
  SideGeom geom[2];
  geom[0] = {+1, rng.uniform(4.2, 5.6)};
  geom[1] = {-1, rng.uniform(4.2, 5.6)};

  const double wall_half = 0.5 * L.wall;
  auto add_room = [&](char code, int floor, Rect r, int top_floor = -1) {
    LayoutRoom room;
    room.index = static_cast<int>(L.rooms.size());
    room.code = code;
    room.floor = floor;
    room.top_floor = top_floor < 0 ? floor : top_floor;
    room.rect = r;
    room.outdoor = is_outdoor(code);
    L.rooms.push_back(room);
    return room.index;
  };
  auto add_opening = [&](Opening::Kind kind, int a, int b, int axis, double coord, double s0,
                         double s1, double z0, double z1) {
    Opening o;
    o.kind = kind;
    o.room_a = a;
    o.room_b = b;
    o.axis = axis;
    o.coord = coord;
    o.s0 = s0;
    o.s1 = s1;
    o.z0 = z0;
    o.z1 = z1;
    L.openings.push_back(o);
  };
  auto door_in = [&](double lo, double hi, double width) {
    // a door of `width` somewhere in [lo, hi] with 0.25 m of wall either side when possible
    const double margin = 0.25;
    if (hi - lo < width + 2 * margin) {
      const double c = 0.5 * (lo + hi);
      const double w = std::min(width, hi - lo - 0.2);
      return std::pair{c - 0.5 * w, c + 0.5 * w};
    }
    const double s0 = rng.uniform(lo + margin, hi - margin - width);
    return std::pair{s0, s0 + width};
  };

  std::vector<int> stair_rooms_pending(L.num_floors, -1);  // flight room awaiting its top opening
  for (int f = 0; f < L.num_floors; ++f) {
    const double z = L.floor_z(f);
    FloorProg& fp = prog[f];
    const double length = floor_length[f];
    // Hallway segments along the corridor, split at even intervals.
    std::vector<int> halls;
    for (int h = 0; h < fp.halls; ++h) {
      const double x0 = length * h / fp.halls, x1 = length * (h + 1) / fp.halls;
      halls.push_back(add_room('h', f, {x0, 0.0, x1, corridor_w}));
      if (h > 0)  // open passage between consecutive hallway regions
        add_opening(Opening::kPassage, halls[h - 1], halls[h], 0, x0, 0.1, corridor_w - 0.1, z,
                    z + L.ceiling);
    }
    auto hall_at = [&](double x) {
      const int h = std::clamp(static_cast<int>(x / length * fp.halls), 0, fp.halls - 1);
      return halls[h];
    };
    for (int s = 0; s < 2; ++s) {
      const SideGeom& g = geom[s];
      auto& side = fp.side[s];
      double sum = 0.0;
      for (const Slot& sl : side) sum += sl.width;
      const double fixed = (!side.empty() && (side[0].stair || side[0].well)) ? kStairSlotWidth : 0.0;
      const double stretch = (sum - fixed) > 0 ? (length - fixed) / (sum - fixed) : 1.0;
      const double wall_y = s == 0 ? corridor_w : 0.0;  // plane between corridor and slots
      const double far_y = s == 0 ? corridor_w + g.depth : -g.depth;
      double x = 0.0;
      int prev_primary = -1;
      char prev_code = 0;
      Rect prev_front;
      for (const Slot& sl : side) {
        const double w = (sl.stair || sl.well) ? sl.width : sl.width * stretch;
        const double x0 = x, x1 = x + w;
        x = x1;
        if (sl.well) {
          // The stair room of the floor below reaches up here: open its top to this corridor.
          const int room = stair_rooms_pending[f - 1];
          add_opening(Opening::kDoor, room, hall_at(x1 - 0.6), 1, wall_y, x1 - 1.1, x1 - 0.15, z,
                      z + 2.1);
          prev_primary = -1;
          prev_code = 0;
          continue;
        }
        const Rect full{x0, std::min(wall_y, far_y), x1, std::max(wall_y, far_y)};
        if (sl.stair) {
          // Flight along +x in the band next to the corridor; the far part of the slot is a well.
          const double band0 = s == 0 ? wall_y : wall_y - kStairBand;
          const double band1 = band0 + kStairBand;
          StairFlight fl;
          fl.x_start = x0 + 1.0;
          fl.x_end = x0 + 5.0;
          fl.y0 = band0 + wall_half;
          fl.y1 = band1 - wall_half;
          fl.z_bottom = z;
          fl.z_top = L.floor_z(f + 1);
          int lower, upper;
          if (sl.stair_split) {
            const double xm = x0 + 3.6;
            lower = add_room('s', f, {x0, full.y0, xm, full.y1}, f + 1);
            upper = add_room('s', f, {xm, full.y0, x1, full.y1}, f + 1);
            add_opening(Opening::kPassage, lower, upper, 0, xm, full.y0 + 0.1, full.y1 - 0.1, z,
                        fl.z_top + L.ceiling);
          } else {
            lower = upper = add_room('s', f, full, f + 1);
          }
          fl.room = lower;
          fl.upper_room = upper;
          L.flights.push_back(fl);
          add_opening(Opening::kDoor, lower, hall_at(x0 + 0.6), 1, wall_y, x0 + 0.1, x0 + 1.0, z,
                      z + 2.1);
          stair_rooms_pending[f] = upper;
          prev_primary = -1;
          prev_code = 0;
          continue;
        }
        // Primary (or side room) in front, back rooms in a strip at the far side.
        double back_depth = 0.0;
        if (!sl.back.empty()) back_depth = std::min(g.depth - 2.6, rng.uniform(1.7, 2.5));
        const double split_y = far_y - g.sign * back_depth;
        const Rect front{x0, std::min(wall_y, split_y), x1, std::max(wall_y, split_y)};
        const int primary = add_room(sl.primary, f, front);
        // the wall shared with the previous slot's primary spans the overlap of both fronts
        const double ov0 = std::max(front.y0, prev_front.y0), ov1 = std::min(front.y1, prev_front.y1);
        const bool shares_wall = prev_primary >= 0 && ov1 - ov0 > 1.2;
        if (sl.side && shares_wall) {
          const auto [s0, s1] = door_in(ov0, ov1, 1.0);
          add_opening(Opening::kDoor, prev_primary, primary, 0, x0, s0, s1, z, z + 2.1);
        } else {
          const auto [s0, s1] = door_in(x0, x1, 0.9);
          add_opening(Opening::kDoor, primary, hall_at(0.5 * (s0 + s1)), 1, wall_y, s0, s1, z, z + 2.1);
          if (shares_wall && rng.chance(side_door_probability(prev_code, sl.primary))) {
            const auto [t0, t1] = door_in(ov0, ov1, 0.9);
            add_opening(Opening::kDoor, prev_primary, primary, 0, x0, t0, t1, z, z + 2.1);
          }
        }
        // Back rooms split the strip across the slot's width.
        const int nb = static_cast<int>(sl.back.size());
        int prev_back = -1;
        char prev_back_code = 0;
        for (int b = 0; b < nb; ++b) {
          const double bx0 = x0 + w * b / nb, bx1 = x0 + w * (b + 1) / nb;
          const Rect br{bx0, std::min(split_y, far_y), bx1, std::max(split_y, far_y)};
          const int room = add_room(sl.back[b], f, br);
          const auto [s0, s1] = door_in(bx0, bx1, 0.85);
          add_opening(Opening::kDoor, primary, room, 1, split_y, s0, s1, z, z + 2.1);
          if (prev_back >= 0 && rng.chance(side_door_probability(prev_back_code, sl.back[b]))) {
            const auto [t0, t1] = door_in(br.y0, br.y1, 0.8);
            add_opening(Opening::kDoor, prev_back, room, 0, bx0, t0, t1, z, z + 2.1);
          }
          prev_back = room;
          prev_back_code = sl.back[b];
        }
        prev_primary = primary;
        prev_code = sl.primary;
        prev_front = front;
      }
    }
  }
  add_windows(L, rng);
  place_furniture(L, rng);
  return L;
}

Building generate_building(const std::string& split, uint64_t seed, int k) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    const Layout layout = generate_layout(split, seed, k, attempt);
    Building b = build_geometry(layout);
    compute_navigability(b, layout);
    if (navigation_connected(b.nav) && every_region_has_viewpoint(b)) return b;
  }
  throw Error("gen", "building " + std::to_string(k) + " of split " + split +
                         ": no connected plan in 20 attempts");
}

}  // namespace toponav::sim
