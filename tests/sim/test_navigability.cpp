// Navigability on a hand-built plan: walls block, doorways pass, door leaves do not block, stairs
// link floors.
#include <gtest/gtest.h>

#include "sim/procgen/geometry_builder.h"
#include "sim/navigability.h"
#include "sim/furniture/library.h"

using namespace toponav::sim;

namespace {

// Floor 0: hallway h (0..10 × 0..2), room A (0..5 × 2..7) with a door to h, room B (5..10 × 2..7)
// sharing a wall with A and NO door to A (only one to h), room C (0..5 × -5..0) with no door at
// all except through a door leaf flagged passable (added separately). A stair room S on the
// south side (5..11.2 × -5..0) climbs to floor 1, whose hallway H1 (0..10 × 0..2) it opens onto.
Layout fixture() {
  Layout L;
  L.id = "fixture";
  L.num_floors = 2;
  auto room = [&](char code, int floor, Rect r, int top = -1) { return add_room(L, code, floor, r, top); };
  auto door = [&](int a, int b, int axis, double c, double s0, double s1, double z0) {
    add_door(L, a, b, {axis, c, s0, s1}, z0);
  };
  const int h = room('h', 0, {0, 0, 11.2, 2});
  const int a = room('b', 0, {0, 2, 5, 7});
  const int b = room('o', 0, {5, 2, 11.2, 7});
  const int c = room('c', 0, {0, -5, 5, 0});
  const int s = room('s', 0, {5, -5, 11.2, 0}, 1);
  const int h1 = room('h', 1, {0, 0, 11.2, 2});
  door(a, h, 1, 2.0, 2.0, 2.9, 0.0);
  door(b, h, 1, 2.0, 8.0, 8.9, 0.0);
  door(c, h, 1, 0.0, 2.0, 2.9, 0.0);  // gets a closed, passable door leaf below
  door(s, h, 1, 0.0, 5.1, 6.0, 0.0);
  door(s, h1, 1, 0.0, 10.2, 11.1, 3.0);
  StairFlight fl;
  fl.room = fl.upper_room = s;
  fl.x_start = 6.0;
  fl.x_end = 10.0;
  fl.landing_end = 11.15;
  fl.y0 = -1.35;
  fl.y1 = -0.05;
  fl.z_bottom = 0.0;
  fl.z_top = 3.0;
  L.flights.push_back(fl);
  return L;
}

std::vector<int> in_region(const NavGraph& g, int region) {
  std::vector<int> out;
  for (int i = 0; i < g.size(); ++i)
    if (g.viewpoints[i].region_index == region) out.push_back(i);
  return out;
}

bool any_edge(const NavGraph& g, int ra, int rb) {
  for (int i : in_region(g, ra))
    for (int j : in_region(g, rb))
      if (g.unobstructed[i][j]) return true;
  return false;
}

Building built(bool leaf_passable) {
  const Layout L = fixture();
  Building b = build_geometry(L, FurnitureLibrary{});
  // a closed door leaf in C's doorway (5 cm thick, the doorway's size)
  Box leaf;
  leaf.min = {2.0, -0.03, 0.0};
  leaf.max = {2.9, 0.03, kDoorHeight};
  b.mesh->add_box(leaf, 3, -1, 0, leaf_passable ? kTriPassable : 0);
  compute_navigability(b, L);
  return b;
}

}  // namespace

TEST(Navigability, MatricesSymmetricAndConnected) {
  const Building b = built(true);
  const NavGraph& g = b.nav;
  ASSERT_GT(g.size(), 8);
  for (int i = 0; i < g.size(); ++i)
    for (int j = 0; j < g.size(); ++j) {
      EXPECT_EQ(g.unobstructed[i][j], g.unobstructed[j][i]);
      EXPECT_EQ(g.visible[i][j], g.visible[j][i]);
      if (g.unobstructed[i][j]) EXPECT_TRUE(g.visible[i][j]);
    }
  EXPECT_TRUE(navigation_connected(g));
  EXPECT_TRUE(every_region_has_viewpoint(b));
}

TEST(Navigability, NoEdgeThroughAWallDoorwaysPass) {
  const Building b = built(true);
  EXPECT_FALSE(any_edge(b.nav, 1, 2)) << "rooms A and B share a wall without a door";
  EXPECT_TRUE(any_edge(b.nav, 0, 1)) << "A's doorway to the hallway";
  EXPECT_TRUE(any_edge(b.nav, 0, 2)) << "B's doorway to the hallway";
  // no hop is longer than the configured maximum
  const NavConfig cfg;
  for (int i = 0; i < b.nav.size(); ++i)
    for (int j : b.nav.neighbours(i)) {
      const Eigen::Vector3d d = b.nav.viewpoints[i].position - b.nav.viewpoints[j].position;
      EXPECT_LE(std::hypot(d.x(), d.y()), cfg.max_edge + 1e-9);
      EXPECT_LE(std::abs(d.z()), cfg.max_rise + 1e-9);
    }
}

TEST(Navigability, PassableDoorLeafDoesNotBlockButSolidOneDoes) {
  EXPECT_TRUE(any_edge(built(true).nav, 0, 3));
  EXPECT_FALSE(any_edge(built(false).nav, 0, 3));
}

TEST(Navigability, StairsLinkFloors) {
  const Building b = built(true);
  EXPECT_TRUE(any_edge(b.nav, 0, 4)) << "bottom of the stair to the ground-floor hallway";
  EXPECT_TRUE(any_edge(b.nav, 4, 5)) << "top of the stair to the upper hallway";
  // stair viewpoints climb: their heights span both floors' camera heights
  double lo = 1e9, hi = -1e9;
  for (int i : in_region(b.nav, 4)) {
    lo = std::min(lo, b.nav.viewpoints[i].position.z());
    hi = std::max(hi, b.nav.viewpoints[i].position.z());
  }
  EXPECT_NEAR(lo, 1.5, 1e-6);
  EXPECT_NEAR(hi, 4.5, 1e-6);
  EXPECT_GE(in_region(b.nav, 4).size(), 4u) << "viewpoints along the flight";
}
