#include "sim/procgen/generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "sim/error.h"
#include "sim/furniture/placement.h"
#include "sim/furniture/library.h"
#include "sim/procgen/geometry_builder.h"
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
    {'b', 105}, {'a', 48}, {'o', 32}, {'z', 28}, {'l', 8}, {'d', 10}, {'k', 5},
    {'n', 16},  {'c', 14}, {'f', 12}, {'j', 14}, {'S', 12}, {'m', 13}, {'w', 6},
    {'t', 4},   {'u', 5},  {'p', 10}, {'y', 6},  {'v', 7},  {'r', 7},  {'g', 5},  {'e', 3},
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
    {'b', 'y', 0.40, Place::kBack, 2}, {'b', 'p', 0.15, Place::kBack, 1},
    {'b', 'a', 0.70, Place::kBack, 3}, {'b', 'c', 0.35, Place::kBack, 3},
    {'b', 'a', 0.30, Place::kSide, 3},
    {'e', 'a', 0.10, Place::kBack, 3}, {'w', 'a', 0.30, Place::kBack, 3},
    {'r', 'a', 0.30, Place::kBack, 3}, {'n', 'a', 0.15, Place::kBack, 3},
    {'m', 'a', 0.15, Place::kBack, 3}, {'l', 'a', 0.10, Place::kSide, 3},
    {'a', 't', 0.12, Place::kBack, 3}, {'a', 'c', 0.12, Place::kBack, 3},
    {'k', 'd', 0.30, Place::kSide, 3}, {'k', 'f', 0.20, Place::kSide, 3},
    {'k', 'j', 0.15, Place::kBack, 3}, {'k', 'p', 0.20, Place::kBack, 1},
    {'d', 'k', 0.55, Place::kSide, 3}, {'d', 'l', 0.25, Place::kSide, 3},
    {'l', 'd', 0.50, Place::kSide, 3}, {'l', 'f', 0.15, Place::kSide, 3},
    {'l', 'p', 0.30, Place::kBack, 1}, {'l', 'y', 0.30, Place::kBack, 2},
    {'e', 'p', 0.20, Place::kBack, 1}, {'e', 'd', 0.20, Place::kSide, 3},
    {'e', 'f', 0.15, Place::kSide, 3}, {'b', 'b', 0.10, Place::kSide, 3},
    {'e', 'l', 0.35, Place::kSide, 3},
    {'e', 'c', 0.10, Place::kBack, 3}, {'f', 'k', 0.20, Place::kSide, 3},
    {'e', 'k', 0.15, Place::kSide, 3},
    {'f', 'p', 0.30, Place::kBack, 1}, {'f', 'y', 0.20, Place::kBack, 2},
    {'o', 'c', 0.15, Place::kBack, 3}, {'o', 'a', 0.12, Place::kBack, 3},
    {'S', 'a', 0.35, Place::kBack, 3}, {'g', 'j', 0.30, Place::kSide, 1},
    {'j', 'u', 0.25, Place::kBack, 3}, {'n', 'y', 0.30, Place::kBack, 2},
    {'n', 'p', 0.20, Place::kBack, 1}, {'z', 'c', 0.10, Place::kBack, 3},
    {'p', 'p', 0.35, Place::kBack, 1}, {'m', 'o', 0.10, Place::kSide, 3},
    {'w', 'a', 0.15, Place::kBack, 3},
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
  return it == p.end() ? 0.20 : it->second;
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
  int stair_dir = 0;            //!< +1 / -1: the flight rises along ±x; 0: drawn at random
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
    if (floor > 0 && (t.code == 'g' || t.code == 'e' || t.code == 'p')) x = 0.0;  // ground only
    if (floor == 0 && t.code == 'y') x = 0.0;  // balconies are upstairs
    if (floor == 0 && t.code == 'b') x *= 0.6;                   // bedrooms mostly upstairs
    w.push_back(x);
  }
  return kPrimaryWeights[rng.weighted(w)].code;
}

/// Appends the children of the last slot's room: back rooms into its slot, and at most one
/// side room as the next slot, which may have children of its own (living → dining → kitchen).
void add_children(Rng& rng, int floor, std::vector<Slot>& slots, int& budget, int depth = 0,
                  char grandparent = 0) {
  const char parent = slots.back().primary;
  const int bit = floor == 0 ? 1 : 2;
  char side_child = 0;
  for (const ChildRule& r : kChildRules) {
    if (r.parent != parent || !(r.floors & bit) || budget <= 0) continue;
    if (r.place == Place::kSide && (side_child || depth >= 2 || r.child == grandparent)) continue;
    if (r.place == Place::kBack && slots.back().back.size() >= 2) continue;
    if (!rng.chance(r.p)) continue;
    if (r.place == Place::kBack)
      slots.back().back.push_back(r.child);
    else
      side_child = r.child;
    --budget;
  }
  if (side_child) {
    Slot s;
    s.primary = side_child;
    s.side = true;
    slots.push_back(s);
    add_children(rng, floor, slots, budget, depth + 1, parent);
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
    // The ground floor's social cluster: an entry, then a living room with dining room and
    // kitchen beside it (their rules chain them), or a kitchen off the hall.
    if (rng.chance(0.85)) push_primary('e');
    if (rng.chance(0.5)) push_primary('l');
    bool kitchen = false;
    for (const Slot& s : slots) kitchen = kitchen || s.primary == 'k';
    if (!kitchen && rng.chance(0.5)) push_primary('k');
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

Layout generate_layout(const std::string& split, uint64_t seed, int k, int attempt, const FurnitureLibrary& lib) {
  default_split_count(split);  // validates the split
  Rng rng(hash64("layout/" + split + "/" + std::to_string(seed) + "/" + std::to_string(k) + "/" +
                 std::to_string(attempt)));
  Layout L;
  L.id = generated_building_id(split, seed, k);

  // Size: rooms per building roughly log-normal around the real median (~19), 1–3 floors.
  const int target = std::clamp(static_cast<int>(std::lround(std::exp(std::log(20.0) + 0.55 * normal(rng)))), 5, 64);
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
    fp.halls = std::clamp(static_cast<int>(std::lround(share / 6.0 + rng.uniform(-0.5, 0.5))), 1, 6);
    int rooms = std::max(1, share - fp.halls);
    // Stair slots at the start of a side: flight f→f+1 on side f % 2, its well on floor f+1.
    for (int s = 0; s < 2; ++s) {
      if (f < L.num_floors - 1 && s == f % 2) {
        Slot st;
        st.stair = true;
        st.width = kStairSlotWidth;
        st.stair_split = rng.chance(0.45) ? 1 : 0;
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
  for (auto& fp : prog)
    for (auto& side : fp.side)
      for (Slot& sl : side)
        if (!sl.stair && !sl.well) {
          const Size sz = slot_width(sl.primary);
          sl.width = rng.uniform(sz.lo, sz.hi);
        }
  // Stairs sit part-way along their side, so rooms flank both ends of a flight; the slots before
  // its well on the floor above are rescaled to end exactly where the flight starts.
  for (int f = 0; f + 1 < L.num_floors; ++f) {
    auto& lower = prog[f].side[f % 2];
    auto& upper = prog[f + 1].side[f % 2];
    // On the ground floor the flight usually starts beside the entry (the first room of the
    // side): at the start of the side, rising away from it.
    if (f == 0 && rng.chance(0.7)) {
      lower[0].stair_dir = -1;
      continue;
    }
    const int m = std::min<int>(rng.range(0, 2), static_cast<int>(lower.size()) - 1);
    if (m <= 0 || upper.size() < 2) continue;
    double x = 0.0;
    for (int i = 1; i <= m; ++i) x += lower[i].width;
    int best = 1;
    double acc = 0.0, best_err = 1e30;
    for (int i = 1; i < static_cast<int>(upper.size()); ++i) {
      acc += upper[i].width;
      if (std::abs(acc - x) < best_err) best_err = std::abs(acc - x), best = i;
    }
    double sum = 0.0;
    for (int i = 1; i <= best; ++i) sum += upper[i].width;
    for (int i = 1; i <= best; ++i) upper[i].width *= x / sum;
    std::rotate(lower.begin(), lower.begin() + 1, lower.begin() + 1 + m);
    std::rotate(upper.begin(), upper.begin() + 1, upper.begin() + 1 + best);
  }
  std::vector<double> floor_length(L.num_floors);
  for (int f = 0; f < L.num_floors; ++f) {
    auto& fp = prog[f];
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

  struct PendingStair {
    int upper = -1;    //!< the room holding the top landing
    double dir = 1.0;  //!< +1: the flight rises along +x
  };
  std::vector<PendingStair> stairs_up(L.num_floors);  // flight from floor f, awaiting its top
  struct EdgeRoom {
    int room;
    char code;
    double y0, y1;
  };
  struct PendingSideDoor {
    int room = -1;          //!< stair room whose landing touches the next slot
    double y0 = 0, y1 = 0;  //!< the landing's extent across the wall
    double x = 0;           //!< the wall between them, m
  };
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
      // Only slots after a stair (or well) stretch, so the flight stays aligned with its well.
      int fixed_until = -1;
      for (int i = 0; i < static_cast<int>(side.size()); ++i)
        if (side[i].stair || side[i].well) fixed_until = i;
      double fixed = 0.0, sum = 0.0;
      for (int i = 0; i < static_cast<int>(side.size()); ++i) (i <= fixed_until ? fixed : sum) += side[i].width;
      const double stretch = sum > 0 ? (length - fixed) / sum : 1.0;
      int slot_index = -1;
      const double wall_y = s == 0 ? corridor_w : 0.0;  // plane between corridor and slots
      const double far_y = s == 0 ? corridor_w + g.depth : -g.depth;
      double x = 0.0;
      int prev_primary = -1;
      char prev_code = 0;
      Rect prev_front;
      PendingSideDoor pending_side_door;
      std::vector<EdgeRoom> prev_column;  // rooms of the previous slot along its x1 wall
      for (const Slot& sl : side) {
        ++slot_index;
        const double w = slot_index <= fixed_until ? sl.width : sl.width * stretch;
        const double x0 = x, x1 = x + w;
        x = x1;
        // The band next to the corridor holds the flight; the far part of a stair slot is a well.
        const double band0 = s == 0 ? wall_y : wall_y - kStairBand;
        const double band1 = band0 + kStairBand;
        if (sl.well) {
          // The stair room of the floor below reaches up here: open its top landing.
          const PendingStair& ps = stairs_up[f - 1];
          const bool top_at_x1 = ps.dir > 0;
          const bool to_next = top_at_x1 && rng.chance(0.75);
          const bool to_prev = !top_at_x1 && prev_primary >= 0 && rng.chance(0.75);
          if (to_prev)
            add_opening(Opening::kDoor, prev_primary, ps.upper, 0, x0, band0 + 0.2, band1 - 0.2, z, z + 2.1);
          if ((!to_next && !to_prev) || rng.chance(0.5)) {
            const double d0 = top_at_x1 ? x1 - 1.1 : x0 + 0.15;
            add_opening(Opening::kDoor, ps.upper, hall_at(d0 + 0.45), 1, wall_y, d0, d0 + 0.95, z, z + 2.1);
          }
          if (to_next) pending_side_door = {ps.upper, band0, band1, x1};
          prev_primary = -1;
          prev_code = 0;
          prev_column.clear();
          continue;
        }
        const Rect full{x0, std::min(wall_y, far_y), x1, std::max(wall_y, far_y)};
        if (sl.stair) {
          StairFlight fl;
          const double dir = sl.stair_dir != 0 ? sl.stair_dir : (rng.chance(0.5) ? 1.0 : -1.0);
          const double xs = dir > 0 ? x0 : x1;  // the bottom end
          fl.x_start = xs + dir * 1.0;
          fl.x_end = xs + dir * 5.0;
          fl.landing_end = (dir > 0 ? x1 : x0) - dir * wall_half;
          fl.y0 = band0 + wall_half;
          fl.y1 = band1 - wall_half;
          fl.z_bottom = z;
          fl.z_top = L.floor_z(f + 1);
          int lower, upper;
          if (sl.stair_split) {
            fl.split_x = xs + dir * 3.6;
            const Rect a{std::min(xs, fl.split_x), full.y0, std::max(xs, fl.split_x), full.y1};
            const Rect b{dir > 0 ? fl.split_x : x0, full.y0, dir > 0 ? x1 : fl.split_x, full.y1};
            lower = add_room('s', f, a, f + 1);
            upper = add_room('s', f, b, f + 1);
            add_opening(Opening::kPassage, lower, upper, 0, fl.split_x, full.y0 + 0.1, full.y1 - 0.1,
                        z, fl.z_top + L.ceiling);
          } else {
            lower = upper = add_room('s', f, full, f + 1);
          }
          fl.room = lower;
          fl.upper_room = upper;
          L.flights.push_back(fl);
          // The bottom opens to the corridor, or (bottom at the x1 end) also to the next room.
          const bool bottom_at_x1 = dir < 0;
          const bool to_next = bottom_at_x1 && rng.chance(0.75);
          const bool to_prev = !bottom_at_x1 && prev_primary >= 0 && rng.chance(0.75);
          if (to_prev)
            add_opening(Opening::kDoor, prev_primary, lower, 0, x0, band0 + 0.2, band1 - 0.2, z, z + 2.1);
          if ((!to_next && !to_prev) || rng.chance(0.4)) {
            const double d0 = bottom_at_x1 ? x1 - 1.0 : x0 + 0.1;
            add_opening(Opening::kDoor, lower, hall_at(d0 + 0.45), 1, wall_y, d0, d0 + 0.9, z, z + 2.1);
          }
          if (to_next) pending_side_door = {lower, band0, band1, x1};
          stairs_up[f] = {upper, dir};
          prev_primary = -1;
          prev_code = 0;
          prev_column.clear();
          continue;
        }
        // Primary (or side room) in front, back rooms in a strip at the far side.
        double back_depth = 0.0;
        if (!sl.back.empty()) back_depth = std::min(g.depth - 2.6, rng.uniform(1.7, 2.5));
        const double split_y = far_y - g.sign * back_depth;
        const Rect front{x0, std::min(wall_y, split_y), x1, std::max(wall_y, split_y)};
        const int primary = add_room(sl.primary, f, front);
        if (pending_side_door.room >= 0) {  // a stair landing beside this room opens into it
          const double lo = std::max(pending_side_door.y0, front.y0), hi = std::min(pending_side_door.y1, front.y1);
          add_opening(Opening::kDoor, pending_side_door.room, primary, 0, x0, lo + 0.2, hi - 0.2, z, z + 2.1);
          pending_side_door = {};
        }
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
        std::vector<EdgeRoom> column = {{primary, sl.primary, front.y0, front.y1}};  // along x0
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
          if (b == 0) column.push_back({room, sl.back[b], br.y0, br.y1});
          prev_back = room;
          prev_back_code = sl.back[b];
        }
        // Rooms of the previous slot along the shared wall x = x0 (other than the two primaries,
        // handled above) may get a door too: a closet between two bedrooms, a bath between two.
        for (const EdgeRoom& p : prev_column)
          for (const EdgeRoom& c : column) {
            if (p.room == prev_primary && c.room == primary) continue;
            const double lo = std::max(p.y0, c.y0), hi = std::min(p.y1, c.y1);
            if (hi - lo < 1.2 || !rng.chance(side_door_probability(p.code, c.code))) continue;
            const auto [t0, t1] = door_in(lo, hi, 0.8);
            add_opening(Opening::kDoor, p.room, c.room, 0, x0, t0, t1, z, z + 2.1);
          }
        prev_column = {{primary, sl.primary, front.y0, front.y1}};
        if (nb > 0) {
          const LayoutRoom& last = L.rooms.back();
          prev_column.push_back({last.index, last.code, last.rect.y0, last.rect.y1});
        }
        prev_primary = primary;
        prev_code = sl.primary;
        prev_front = front;
      }
      if (pending_side_door.room >= 0) {  // no room beside the landing: open it to the corridor
        const double d1 = pending_side_door.x - 0.15;
        add_opening(Opening::kDoor, pending_side_door.room, hall_at(d1 - 0.45), 1, wall_y, d1 - 0.9, d1,
                    z, z + 2.1);
      }
    }
  }
  add_windows(L, rng);
  place_furniture(L, rng, lib);
  return L;
}

Building generate_building(const std::string& split, uint64_t seed, int k, const FurnitureLibrary& lib) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    const Layout layout = generate_layout(split, seed, k, attempt, lib);
    if (!has_minimum_furniture(layout, lib.table())) continue;  // a room too cramped for its must-haves
    Building b = build_geometry(layout, lib);
    compute_navigability(b, layout);
    if (navigation_connected(b.nav) && every_region_has_viewpoint(b)) return b;
  }
  throw Error("gen", "building " + std::to_string(k) + " of split " + split +
                         ": no connected plan in 20 attempts");
}

}  // namespace toponav::sim
