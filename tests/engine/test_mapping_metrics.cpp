// Mapping metrics on a hand-made scene graph.
#include <gtest/gtest.h>

#include "engine/mapping_metrics.h"
#include "tests/engine/toy_building.h"

using namespace toponav;
using namespace toponav::engine;

TEST(MappingMetrics, CountsRoomsPurityAndFusedTypeByHand) {
  // true regions: vp0, vp1 in kitchen region 0; vp2 in hallway region 1; vp3 in bedroom region 2
  const auto b = test::toy_building({{0, 0, 0, 'k'}, {1, 0, 0, 'k'}, {3, 0, 1, 'h'}, {5, 0, 2, 'b'}},
                                    {{0, 1}, {1, 2}, {2, 3}});
  SceneGraph g;
  // the map merged vp1 and vp2 (impure room), split nothing else: rooms {vp0}, {vp1, vp2}, {vp3}
  g.add_camera(0, "vp0", {0, 0, 0}, one_hot('k'), -1, 0);
  g.add_camera(1, "vp1", {1, 0, 0}, one_hot('k'), -1, 1);
  g.add_camera(2, "vp2", {3, 0, 0}, one_hot('k'), 1, 2);  // seen as kitchen: wrong
  g.add_camera(3, "vp3", {5, 0, 0}, one_hot('o'), -1, 3);  // bedroom seen as office: wrong
  MappingTally t;
  t.add(g, b->nav);
  const MappingMetrics m = t.result();
  EXPECT_EQ(m.episodes, 1);
  EXPECT_DOUBLE_EQ(m.rooms_created, 3.0);
  EXPECT_DOUBLE_EQ(m.rooms_visited, 3.0);
  EXPECT_DOUBLE_EQ(m.purity, 75.0);        // room {vp1, vp2}: 1 of 2 in its majority region
  EXPECT_DOUBLE_EQ(m.completeness, 75.0);  // kitchen split over two rooms
  EXPECT_NEAR(m.room_type_accuracy, 200.0 / 3.0, 1e-9);  // {vp0} k ok, {vp1,vp2} k ok (majority tie → first), {vp3} wrong
  EXPECT_DOUBLE_EQ(m.camera_accuracy, 50.0);
  EXPECT_DOUBLE_EQ(m.fused_camera_accuracy, 50.0);
}
