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

/// One room of a slot's program.
struct ProgRoom {
  char code;
  Place place = Place::kBack;
};

/// A slot: primary (or side room) plus back rooms.
struct Slot {
  char primary = kOtherRoomCode;
  bool side = false;            //!< door to the previous slot's primary instead of the corridor
  std::vector<char> back;       //!< 0–2 rooms in the back strip
  double width = 3.0;           //!< along the corridor, m
  bool stair = false;           //!< the stair slot (flight to the floor above)
  bool well = false;            //!< upper half of the flight from the floor below
  int stair_dir = 0;            //!< +1 / -1: the flight rises along ±x; 0: drawn at random
  int stair_split = 0;          //!< stair slot made of two regions
};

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

// ---- the programme of each floor ------------------------------------------------------------

constexpr double kStairSlotWidth = 6.2;   // bottom landing 1.0 + run 4.0 + top landing 1.2, m
constexpr double kStairBand = 1.4;        // flight width, m

/// The slots of one floor and the number of hallway regions its corridor is split into.
struct FloorProg {
  std::vector<Slot> side[2];  //!< 0: north, 1: south
  int halls = 1;
};

double side_sum(const std::vector<Slot>& side) {
  double sum = 0.0;
  for (const Slot& sl : side) sum += sl.width;
  return sum;
}

struct BuildingSize {
  int rooms = 0;
  int floors = 1;
};

/// Rooms per building roughly log-normal around the real median (~19), 1–3 floors.
BuildingSize draw_size(Rng& rng) {
  BuildingSize s;
  s.rooms = std::clamp(static_cast<int>(std::lround(std::exp(std::log(20.0) + 0.55 * normal(rng)))), 5, 64);
  const double fr = rng.uniform();
  s.floors = s.rooms < 9 ? 1 : (fr < 0.30 ? 1 : (fr < 0.78 ? 2 : 3));
  if (s.rooms > 40 && s.floors == 1) s.floors = 2;
  return s;
}

/// Per floor: its share of the rooms, its hallway count, and on each side the stair slot (flight
/// f→f+1 on side f % 2) or the well of the flight from below first, then the side's rooms.
std::vector<FloorProg> draw_floor_programs(Rng& rng, const BuildingSize& size) {
  const int floors = size.floors;
  std::vector<FloorProg> prog(floors);
  int remaining = size.rooms - 2 * (floors - 1);  // each flight is two rooms' worth
  for (int f = 0; f < floors; ++f) {
    FloorProg& fp = prog[f];
    const int share = std::max(2, remaining / (floors - f));
    remaining -= share;
    fp.halls = std::clamp(static_cast<int>(std::lround(share / 6.0 + rng.uniform(-0.5, 0.5))), 1, 6);
    const int rooms = std::max(1, share - fp.halls);
    for (int s = 0; s < 2; ++s) {
      if (f < floors - 1 && s == f % 2) {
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
  return prog;
}

/// Each room slot's width, from its primary's range (stair slots and wells keep theirs).
void draw_slot_widths(Rng& rng, std::vector<FloorProg>& prog) {
  for (auto& fp : prog)
    for (auto& side : fp.side)
      for (Slot& sl : side)
        if (!sl.stair && !sl.well) {
          const Size sz = slot_width(sl.primary);
          sl.width = rng.uniform(sz.lo, sz.hi);
        }
}

/// Stairs sit part-way along their side, so rooms flank both ends of a flight; the slots before
/// its well on the floor above are rescaled to end exactly where the flight starts.
void place_stairs_along_sides(Rng& rng, std::vector<FloorProg>& prog) {
  for (size_t f = 0; f + 1 < prog.size(); ++f) {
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
}

/// Each floor's corridor is as long as its longer side. A much shorter side gets extra rooms
/// rather than absurdly wide ones.
std::vector<double> floor_lengths(Rng& rng, std::vector<FloorProg>& prog) {
  std::vector<double> lengths(prog.size());
  for (size_t f = 0; f < prog.size(); ++f) {
    auto& fp = prog[f];
    double length = std::max({side_sum(fp.side[0]), side_sum(fp.side[1]), kStairSlotWidth + 3.0});
    for (auto& side : fp.side) {
      while (side_sum(side) < length / 1.3) {
        Slot extra;
        extra.primary = draw_primary(rng, static_cast<int>(f));
        const Size sz = slot_width(extra.primary);
        extra.width = rng.uniform(sz.lo, sz.hi);
        side.push_back(extra);
      }
      length = std::max(length, side_sum(side));
    }
    lengths[f] = length;
  }
  return lengths;
}

// ---- realisation ---------------------------------------------------------------------------

struct SideGeom {
  int sign = 1;          //!< +1 north (y > corridor), -1 south
  double depth = 5.0;    //!< m
};

/// A flight from the floor below whose top landing awaits its doors on this floor.
struct PendingStair {
  int upper = -1;    //!< the room holding the top landing
  double dir = 1.0;  //!< +1: the flight rises along +x
};

/// A room of a slot along the slot's x0 (or x1) wall, as a candidate for a door to the neighbour.
struct EdgeRoom {
  int room;
  char code;
  double y0, y1;
};

/// A stair landing that opens into the next slot's room (or, without one, the corridor).
struct PendingSideDoor {
  int room = -1;          //!< stair room whose landing touches the next slot
  double y0 = 0, y1 = 0;  //!< the landing's extent across the wall
  double x = 0;           //!< the wall between them, m
};

/// A door of `width` somewhere in [lo, hi] with 0.25 m of wall either side when possible.
std::pair<double, double> door_in(Rng& rng, double lo, double hi, double width) {
  const double margin = 0.25;
  if (hi - lo < width + 2 * margin) {
    const double c = 0.5 * (lo + hi);
    const double w = std::min(width, hi - lo - 0.2);
    return {c - 0.5 * w, c + 0.5 * w};
  }
  const double s0 = rng.uniform(lo + margin, hi - margin - width);
  return {s0, s0 + width};
}

/// Floor f's corridor along x from 0 to `length`, split at even intervals into `n` hallway
/// regions with open passages between consecutive ones.
std::vector<int> add_hallways(Layout& L, int f, int n, double length, double corridor_w) {
  const double z = L.floor_z(f);
  std::vector<int> halls;
  for (int h = 0; h < n; ++h) {
    const double x0 = length * h / n, x1 = length * (h + 1) / n;
    halls.push_back(add_room(L, 'h', f, {x0, 0.0, x1, corridor_w}));
    if (h > 0) add_opening(L, Opening::kPassage, halls[h - 1], halls[h], {0, x0, 0.1, corridor_w - 0.1}, z, z + L.ceiling);
  }
  return halls;
}

/// Realises one side of one floor slot by slot along +x: its rooms and their doors, the stair
/// flight or the well of the flight from below. Carries what a slot leaves for the next one (the
/// previous primary and its wall, a landing that opens beside it).
class SideBuilder {
 public:
  SideBuilder(Layout& L, Rng& rng, int floor, int s, const SideGeom& g, double corridor_w, double length,
              const std::vector<int>& halls, std::vector<PendingStair>& stairs_up)
      : L_(L), rng_(rng), f_(floor), z_(L.floor_z(floor)), g_(g), length_(length), halls_(halls), stairs_up_(stairs_up),
        wall_y_(s == 0 ? corridor_w : 0.0), far_y_(s == 0 ? corridor_w + g.depth : -g.depth),
        band0_(s == 0 ? wall_y_ : wall_y_ - kStairBand), band1_(band0_ + kStairBand) {}

  void build(const std::vector<Slot>& side) {
    // Only slots after a stair (or well) stretch, so the flight stays aligned with its well.
    int fixed_until = -1;
    for (int i = 0; i < static_cast<int>(side.size()); ++i)
      if (side[i].stair || side[i].well) fixed_until = i;
    double fixed = 0.0, sum = 0.0;
    for (int i = 0; i < static_cast<int>(side.size()); ++i) (i <= fixed_until ? fixed : sum) += side[i].width;
    const double stretch = sum > 0 ? (length_ - fixed) / sum : 1.0;
    double x = 0.0;
    for (int i = 0; i < static_cast<int>(side.size()); ++i) {
      const Slot& sl = side[i];
      const double w = i <= fixed_until ? sl.width : sl.width * stretch;
      const double x0 = x, x1 = x + w;
      x = x1;
      if (sl.well) {
        well(x0, x1);
      } else if (sl.stair) {
        stair(sl, x0, x1);
      } else {
        rooms(sl, x0, x1, w);
      }
    }
    if (pending_side_door_.room >= 0) {  // no room beside the landing: open it to the corridor
      const double d1 = pending_side_door_.x - 0.15;
      add_door(L_, pending_side_door_.room, hall_at(d1 - 0.45), {1, wall_y_, d1 - 0.9, d1}, z_);
    }
  }

 private:
  int hall_at(double x) const {
    const int n = static_cast<int>(halls_.size());
    return halls_[std::clamp(static_cast<int>(x / length_ * n), 0, n - 1)];
  }

  /// No room holds the flight's neighbour any more: the next slot starts afresh.
  void forget_previous() {
    prev_primary_ = -1;
    prev_code_ = 0;
    prev_column_.clear();
  }

  /// The stair room of the floor below reaches up here: open its top landing.
  void well(double x0, double x1) {
    const PendingStair& ps = stairs_up_[f_ - 1];
    const bool top_at_x1 = ps.dir > 0;
    const bool to_next = top_at_x1 && rng_.chance(0.75);
    const bool to_prev = !top_at_x1 && prev_primary_ >= 0 && rng_.chance(0.75);
    if (to_prev) add_door(L_, prev_primary_, ps.upper, {0, x0, band0_ + 0.2, band1_ - 0.2}, z_);
    if ((!to_next && !to_prev) || rng_.chance(0.5)) {
      const double d0 = top_at_x1 ? x1 - 1.1 : x0 + 0.15;
      add_door(L_, ps.upper, hall_at(d0 + 0.45), {1, wall_y_, d0, d0 + 0.95}, z_);
    }
    if (to_next) pending_side_door_ = {ps.upper, band0_, band1_, x1};
    forget_previous();
  }

  /// The flight to the floor above in the band next to the corridor, in one stair room or two.
  void stair(const Slot& sl, double x0, double x1) {
    const Rect full{x0, std::min(wall_y_, far_y_), x1, std::max(wall_y_, far_y_)};
    const double wall_half = 0.5 * L_.wall;
    StairFlight fl;
    const double dir = sl.stair_dir != 0 ? sl.stair_dir : (rng_.chance(0.5) ? 1.0 : -1.0);
    const double xs = dir > 0 ? x0 : x1;  // the bottom end
    fl.x_start = xs + dir * 1.0;
    fl.x_end = xs + dir * 5.0;
    fl.landing_end = (dir > 0 ? x1 : x0) - dir * wall_half;
    fl.y0 = band0_ + wall_half;
    fl.y1 = band1_ - wall_half;
    fl.z_bottom = z_;
    fl.z_top = L_.floor_z(f_ + 1);
    int lower, upper;
    if (sl.stair_split) {
      fl.split_x = xs + dir * 3.6;
      const Rect a{std::min(xs, fl.split_x), full.y0, std::max(xs, fl.split_x), full.y1};
      const Rect b{dir > 0 ? fl.split_x : x0, full.y0, dir > 0 ? x1 : fl.split_x, full.y1};
      lower = add_room(L_, 's', f_, a, f_ + 1);
      upper = add_room(L_, 's', f_, b, f_ + 1);
      add_opening(L_, Opening::kPassage, lower, upper, {0, fl.split_x, full.y0 + 0.1, full.y1 - 0.1}, z_,
                  fl.z_top + L_.ceiling);
    } else {
      lower = upper = add_room(L_, 's', f_, full, f_ + 1);
    }
    fl.room = lower;
    fl.upper_room = upper;
    L_.flights.push_back(fl);
    // The bottom opens to the corridor, or (bottom at the x1 end) also to the next room.
    const bool bottom_at_x1 = dir < 0;
    const bool to_next = bottom_at_x1 && rng_.chance(0.75);
    const bool to_prev = !bottom_at_x1 && prev_primary_ >= 0 && rng_.chance(0.75);
    if (to_prev) add_door(L_, prev_primary_, lower, {0, x0, band0_ + 0.2, band1_ - 0.2}, z_);
    if ((!to_next && !to_prev) || rng_.chance(0.4)) {
      const double d0 = bottom_at_x1 ? x1 - 1.0 : x0 + 0.1;
      add_door(L_, lower, hall_at(d0 + 0.45), {1, wall_y_, d0, d0 + 0.9}, z_);
    }
    if (to_next) pending_side_door_ = {lower, band0_, band1_, x1};
    stairs_up_[f_] = {upper, dir};
    forget_previous();
  }

  /// A room slot: the primary (or side room) in front, back rooms in a strip at the far side.
  void rooms(const Slot& sl, double x0, double x1, double w) {
    double back_depth = 0.0;
    if (!sl.back.empty()) back_depth = std::min(g_.depth - 2.6, rng_.uniform(1.7, 2.5));
    const double split_y = far_y_ - g_.sign * back_depth;
    const Rect front{x0, std::min(wall_y_, split_y), x1, std::max(wall_y_, split_y)};
    const int primary = front_room(sl, front);
    const std::vector<EdgeRoom> column = back_rooms(sl, primary, front, w, split_y);
    doors_to_previous_column(column, primary, x0);
    prev_column_ = {{primary, sl.primary, front.y0, front.y1}};
    if (!sl.back.empty()) {
      const LayoutRoom& last = L_.rooms.back();
      prev_column_.push_back({last.index, last.code, last.rect.y0, last.rect.y1});
    }
    prev_primary_ = primary;
    prev_code_ = sl.primary;
    prev_front_ = front;
  }

  /// The slot's primary with its door: to the previous primary for a side room, else to the
  /// corridor (and maybe also to the previous primary); a landing beside it opens into it.
  int front_room(const Slot& sl, const Rect& front) {
    const double x0 = front.x0;
    const int primary = add_room(L_, sl.primary, f_, front);
    if (pending_side_door_.room >= 0) {
      const double lo = std::max(pending_side_door_.y0, front.y0), hi = std::min(pending_side_door_.y1, front.y1);
      add_door(L_, pending_side_door_.room, primary, {0, x0, lo + 0.2, hi - 0.2}, z_);
      pending_side_door_ = {};
    }
    // the wall shared with the previous slot's primary spans the overlap of both fronts
    const double ov0 = std::max(front.y0, prev_front_.y0), ov1 = std::min(front.y1, prev_front_.y1);
    const bool shares_wall = prev_primary_ >= 0 && ov1 - ov0 > 1.2;
    if (sl.side && shares_wall) {
      const auto [s0, s1] = door_in(rng_, ov0, ov1, 1.0);
      add_door(L_, prev_primary_, primary, {0, x0, s0, s1}, z_);
    } else {
      const auto [s0, s1] = door_in(rng_, x0, front.x1, 0.9);
      add_door(L_, primary, hall_at(0.5 * (s0 + s1)), {1, wall_y_, s0, s1}, z_);
      if (shares_wall && rng_.chance(side_door_probability(prev_code_, sl.primary))) {
        const auto [t0, t1] = door_in(rng_, ov0, ov1, 0.9);
        add_door(L_, prev_primary_, primary, {0, x0, t0, t1}, z_);
      }
    }
    return primary;
  }

  /// Back rooms split the strip across the slot's width, each entered from the primary (and
  /// maybe from its neighbour). Returns the rooms along the slot's x0 wall.
  std::vector<EdgeRoom> back_rooms(const Slot& sl, int primary, const Rect& front, double w, double split_y) {
    const double x0 = front.x0;
    const int nb = static_cast<int>(sl.back.size());
    int prev_back = -1;
    char prev_back_code = 0;
    std::vector<EdgeRoom> column = {{primary, sl.primary, front.y0, front.y1}};
    for (int b = 0; b < nb; ++b) {
      const double bx0 = x0 + w * b / nb, bx1 = x0 + w * (b + 1) / nb;
      const Rect br{bx0, std::min(split_y, far_y_), bx1, std::max(split_y, far_y_)};
      const int room = add_room(L_, sl.back[b], f_, br);
      const auto [s0, s1] = door_in(rng_, bx0, bx1, 0.85);
      add_door(L_, primary, room, {1, split_y, s0, s1}, z_);
      if (prev_back >= 0 && rng_.chance(side_door_probability(prev_back_code, sl.back[b]))) {
        const auto [t0, t1] = door_in(rng_, br.y0, br.y1, 0.8);
        add_door(L_, prev_back, room, {0, bx0, t0, t1}, z_);
      }
      if (b == 0) column.push_back({room, sl.back[b], br.y0, br.y1});
      prev_back = room;
      prev_back_code = sl.back[b];
    }
    return column;
  }

  /// Rooms of the previous slot along the shared wall x = x0 (other than the two primaries,
  /// handled by front_room) may get a door too: a closet between two bedrooms, a bath between two.
  void doors_to_previous_column(const std::vector<EdgeRoom>& column, int primary, double x0) {
    for (const EdgeRoom& p : prev_column_)
      for (const EdgeRoom& c : column) {
        if (p.room == prev_primary_ && c.room == primary) continue;
        const double lo = std::max(p.y0, c.y0), hi = std::min(p.y1, c.y1);
        if (hi - lo < 1.2 || !rng_.chance(side_door_probability(p.code, c.code))) continue;
        const auto [t0, t1] = door_in(rng_, lo, hi, 0.8);
        add_door(L_, p.room, c.room, {0, x0, t0, t1}, z_);
      }
  }

  Layout& L_;
  Rng& rng_;
  const int f_;
  const double z_;  //!< the floor's height, m
  const SideGeom g_;
  const double length_;  //!< the corridor's, m
  const std::vector<int>& halls_;
  std::vector<PendingStair>& stairs_up_;  //!< per floor: its flight up, awaiting the top landing's doors
  const double wall_y_;  //!< plane between corridor and slots
  const double far_y_;   //!< the slots' far wall
  const double band0_, band1_;  //!< the band next to the corridor that a flight takes
  int prev_primary_ = -1;
  char prev_code_ = 0;
  Rect prev_front_;
  PendingSideDoor pending_side_door_;
  std::vector<EdgeRoom> prev_column_;  //!< rooms of the previous slot along its x1 wall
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
  // The draws happen in this order, phase after phase: reordering them changes every building.
  const BuildingSize size = draw_size(rng);
  L.num_floors = size.floors;
  const double corridor_w = rng.uniform(1.6, 2.2);
  std::vector<FloorProg> prog = draw_floor_programs(rng, size);
  draw_slot_widths(rng, prog);
  place_stairs_along_sides(rng, prog);
  const std::vector<double> length = floor_lengths(rng, prog);
  SideGeom geom[2];
  geom[0] = {+1, rng.uniform(4.2, 5.6)};
  geom[1] = {-1, rng.uniform(4.2, 5.6)};
  std::vector<PendingStair> stairs_up(L.num_floors);
  for (int f = 0; f < L.num_floors; ++f) {
    const std::vector<int> halls = add_hallways(L, f, prog[f].halls, length[f], corridor_w);
    for (int s = 0; s < 2; ++s)
      SideBuilder(L, rng, f, s, geom[s], corridor_w, length[f], halls, stairs_up).build(prog[f].side[s]);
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
