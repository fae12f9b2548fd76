// Floor assignment and the drawn map of small hand-built buildings.
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/error.h"
#include "ui/palette.h"
#include "ui/top_down_map.h"

namespace toponav::ui {
namespace {

sim::Viewpoint vp(const std::string& id, double x, double y, double z, char code, bool included = true) {
  sim::Viewpoint v;
  v.id = id;
  v.position = {x, y, z};
  v.height = 1.5;
  v.region_code = code;
  v.included = included;
  return v;
}

/// Two floors 3 m apart joined by a flight of three viewpoints.
sim::Building graph_only() {
  sim::Building b;
  b.id = "graph_only";
  b.nav.viewpoints = {vp("k0", 0, 0, 1.5, 'k'), vp("k1", 2, 0, 1.55, 'k'), vp("h0", 4, 0, 1.45, 'h'),
                      vp("s0", 5, 0, 2.3, 's'),  vp("s1", 5, 1, 2.9, 's'),  vp("s2", 5, 2, 3.9, 's'),
                      vp("b0", 4, 2, 4.5, 'b'),  vp("b1", 2, 2, 4.5, 'b', false)};
  b.nav.reset_matrices();
  for (int i = 0; i + 1 < b.nav.size(); ++i) b.nav.unobstructed[i][i + 1] = b.nav.unobstructed[i + 1][i] = 1;
  return b;
}

TEST(FloorLevels, ClustersGraphOnlyBuildingsAndPutsStairsOnTheNearestFloor) {
  const FloorLevels lv = floor_levels(graph_only());
  ASSERT_EQ(lv.ids, (std::vector<int>{0, 1}));
  EXPECT_NEAR(lv.z[0], 0.0, 0.06);
  EXPECT_NEAR(lv.z[1], 3.0, 1e-9);
  // s0 stands 0.8 m above floor 0, s1 1.4 m (nearer 0 than 3), s2 2.4 m (nearer 3).
  EXPECT_EQ(lv.viewpoint_level, (std::vector<int>{0, 0, 0, 0, 0, 1, 1, 1}));
}

TEST(FloorLevels, UsesTheBuildingsFloorsWhenPresent) {
  sim::Building b = graph_only();
  b.floors = {{1, 3.0, 5.7}, {0, 0.0, 2.7}};
  const FloorLevels lv = floor_levels(b);
  EXPECT_EQ(lv.ids, (std::vector<int>{0, 1}));  // bottom first
  EXPECT_EQ(lv.viewpoint_level[6], 1);
}

TEST(TopDownMap, DrawsRegionsViewpointsAndPanels) {
  sim::Building b = graph_only();
  b.floors = {{0, 0.0, 2.7}, {1, 3.0, 5.7}};
  sim::Region kitchen;
  kitchen.index = 0;
  kitchen.code = 'k';
  kitchen.box.min = {-1, -1, 0};
  kitchen.box.max = {3, 1, 2.7};
  b.regions = {kitchen};
  const TopDownMap map = draw_top_down_map(b);
  ASSERT_EQ(map.panels.size(), 2u);
  EXPECT_EQ(map.image.type(), CV_8UC3);
  const MapPanel& p0 = map.panels[0];
  EXPECT_EQ(p0.viewpoints.size(), 5u);
  for (int i : p0.viewpoints) EXPECT_TRUE(p0.rect.contains(p0.to_pixel(b.nav.viewpoints[i].position)));

  auto bgr_at = [&](const MapPanel& p, double x, double y) {
    const cv::Point2f px = p.to_pixel({x, y, 0});
    const cv::Vec3b c = map.image.at<cv::Vec3b>(cvRound(px.y), cvRound(px.x));
    return Rgb{c[2], c[1], c[0]};
  };
  EXPECT_EQ(bgr_at(p0, 1.0, -0.6), region_code_color('k'));         // inside the kitchen, no dot
  EXPECT_NE(bgr_at(p0, 0.0, 0.0), region_code_color('k'));          // a viewpoint dot
  EXPECT_EQ(bgr_at(map.panels[1], 2.0, 2.0), (Rgb{255, 255, 255}));  // excluded: hollow
  // +y is up in the image, +x to the right.
  EXPECT_LT(p0.to_pixel({0, 1, 0}).y, p0.to_pixel({0, 0, 0}).y);
  EXPECT_GT(p0.to_pixel({1, 0, 0}).x, p0.to_pixel({0, 0, 0}).x);
}

TEST(TopDownMap, OneFloorOnRequest) {
  const sim::Building b = graph_only();
  TopDownMapConfig cfg;
  cfg.floor = 1;
  const TopDownMap map = draw_top_down_map(b, cfg);
  ASSERT_EQ(map.panels.size(), 1u);
  EXPECT_EQ(map.panels[0].floor, 1);
  cfg.floor = 7;
  EXPECT_THROW(draw_top_down_map(b, cfg), toponav::Error);
}

TEST(TopDownMap, TheFloorsAskedForSideBySide) {
  const sim::Building b = graph_only();
  TopDownMapConfig cfg;
  cfg.floors = {0, 1};
  const TopDownMap both = draw_top_down_map(b, cfg);
  ASSERT_EQ(both.panels.size(), 2u);
  EXPECT_EQ(both.panels[0].floor, 0);
  EXPECT_EQ(both.panels[1].floor, 1);
  EXPECT_LT(both.panels[0].rect.x + both.panels[0].rect.width, both.panels[1].rect.x) << "side by side";
  cfg.floors = {1};
  EXPECT_EQ(draw_top_down_map(b, cfg).panels.size(), 1u);
  cfg.floors = {1, 5};
  EXPECT_THROW(draw_top_down_map(b, cfg), toponav::Error);
}

TEST(TopDownMap, EmptyBuildingStillDraws) {
  sim::Building b;
  b.id = "empty";
  const TopDownMap map = draw_top_down_map(b);
  EXPECT_EQ(map.panels.size(), 1u);
  EXPECT_FALSE(map.image.empty());
}

}  // namespace
}  // namespace toponav::ui
