// Procedural patterns and the sky: names map to patterns, patterns vary in the right places,
// the sky keeps its gradient and shows ground below the horizon.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "sim/building.h"
#include "sim/furniture/library.h"
#include "sim/procgen/generator.h"
#include "sim/render/materials.h"
#include "sim/render/sky.h"

namespace toponav::sim {
namespace {

Material named(const std::string& name) {
  Material m;
  m.name = name;
  return m;
}

TEST(Materials, PatternsFollowTheGeneratorsNames) {
  EXPECT_EQ(material_pattern(named("paint_sage")), Pattern::kPlaster);
  EXPECT_EQ(material_pattern(named("floor_oak")), Pattern::kPlanks);
  EXPECT_EQ(material_pattern(named("floor_walnut")), Pattern::kPlanks);
  EXPECT_EQ(material_pattern(named("stair_wood")), Pattern::kPlanks);
  EXPECT_EQ(material_pattern(named("floor_tile")), Pattern::kTiles);
  EXPECT_EQ(material_pattern(named("floor_carpet")), Pattern::kCarpet);
  EXPECT_EQ(material_pattern(named("floor_slate")), Pattern::kSlate);
  EXPECT_EQ(material_pattern(named("floor_deck")), Pattern::kDeck);
  EXPECT_EQ(material_pattern(named("ceiling_white")), Pattern::kCeiling);
  EXPECT_EQ(material_pattern(named("obj_bed")), Pattern::kPlain);
  EXPECT_EQ(material_pattern(named("Blend Swap CC-0#bed1/wood")), Pattern::kPlain);
  Material explicit_tiles = named("paint_white");
  explicit_tiles.pattern = static_cast<int>(Pattern::kTiles);
  EXPECT_EQ(material_pattern(explicit_tiles), Pattern::kTiles);
  explicit_tiles.pattern = 999;  // unknown ids fall back to the name
  EXPECT_EQ(material_pattern(explicit_tiles), Pattern::kPlaster);
}

TEST(Materials, PlanksDifferAcrossBoardsAndJointsAreDark) {
  const Eigen::Vector3f oak(0.62f, 0.46f, 0.30f), up(0, 0, 1);
  PatternVariant v = pattern_variant(1);
  v.rotate = false;
  v.scale = 1.0f;  // boards 0.15 m wide along x
  std::set<int> shades;
  for (int row = 0; row < 12; ++row) {
    const Eigen::Vector3f a = pattern_albedo(Pattern::kPlanks, oak, {0.4f, 0.075f + 0.15f * row, 0}, up, v);
    shades.insert(static_cast<int>(a.x() * 1000));
  }
  EXPECT_GE(shades.size(), 8u);
  const Eigen::Vector3f joint = pattern_albedo(Pattern::kPlanks, oak, {0.4f, 0.3001f, 0}, up, v);
  const Eigen::Vector3f board = pattern_albedo(Pattern::kPlanks, oak, {0.4f, 0.375f, 0}, up, v);
  EXPECT_LT(joint.x(), 0.7f * board.x());
}

TEST(Materials, TilesHaveGroutAndPlasterStaysClose) {
  const Eigen::Vector3f white(0.8f, 0.8f, 0.78f), up(0, 0, 1), wall(1, 0, 0);
  PatternVariant v = pattern_variant(2);
  v.scale = 1.0f;  // 0.30 m tiles
  const Eigen::Vector3f tile = pattern_albedo(Pattern::kTiles, white, {0.15f, 0.15f, 0}, up, v);
  const Eigen::Vector3f grout = pattern_albedo(Pattern::kTiles, white, {0.3f, 0.15f, 0}, up, v);
  EXPECT_GT((tile - grout).norm(), 0.1f);
  for (float z = 0.0f; z < 2.5f; z += 0.37f) {
    const Eigen::Vector3f p = pattern_albedo(Pattern::kPlaster, white, {0.0f, 1.3f, z}, wall, v);
    EXPECT_LT((p - white.cwiseProduct(v.tint)).norm(), 0.06f);
  }
  EXPECT_EQ(pattern_albedo(Pattern::kPlain, white, {1, 2, 3}, up, v), white);
}

TEST(Materials, VariantsAreDeterministicAndDiffer) {
  const PatternVariant a = pattern_variant(42), b = pattern_variant(42), c = pattern_variant(43);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.tint, b.tint);
  EXPECT_NE(a.seed, c.seed);
  for (uint64_t k = 0; k < 200; ++k) {
    const PatternVariant v = pattern_variant(k);
    EXPECT_GE(v.scale, 0.8f);
    EXPECT_LE(v.scale, 1.25f);
    EXPECT_NEAR(v.tint.y(), 1.0f, 0.061f);
  }
}

TEST(Sky, GradientSunAndGround) {
  SkyParams s;
  s.sun = Eigen::Vector3f(0.35f, -0.55f, 0.76f).normalized();
  const Eigen::Vector3f eye(0, 0, 1.5f);
  EXPECT_TRUE(sky_colour({0, 0, 1}, eye, s).isApprox(s.zenith, 1e-6f));
  const Eigen::Vector3f sun = sky_colour(s.sun, eye, s);
  EXPECT_GT(sun.minCoeff(), 0.9f);
  const Eigen::Vector3f ground = sky_colour(Eigen::Vector3f(0, 1, -0.3f).normalized(), eye, s);
  EXPECT_GT(ground.y(), ground.z());
  // Far below the horizon-ward, the ground fades into haze.
  const Eigen::Vector3f far = sky_colour(Eigen::Vector3f(0, 1, -0.001f).normalized(), eye, s);
  EXPECT_LT((far - s.horizon).norm(), 0.1f);
}

}  // namespace
}  // namespace toponav::sim

namespace toponav::sim {

// Issue 4: every structure material (walls, floors, ceilings, stairs) serves at least three room
// types, so a panorama's colours alone do not name its room. Counted from the meshes the
// generator writes, over the default train split's first buildings.
TEST(Materials, EveryStructureMaterialServesAtLeastThreeRoomTypes) {
  const FurnitureLibrary boxes;  // furniture does not matter here; structure only
  std::map<std::string, std::set<char>> types;
  for (int k = 0; k < 16; ++k) {
    const Building b = generate_building("train", 0, k, boxes);
    ASSERT_TRUE(b.mesh.has_value());
    const TriangleMesh& m = *b.mesh;
    for (size_t t = 0; t < m.num_triangles(); ++t) {
      if (m.tri_object[t] >= 0 || m.tri_region[t] < 0) continue;
      types[m.materials[static_cast<size_t>(m.tri_material[t])].name].insert(
          b.regions[static_cast<size_t>(m.tri_region[t])].code);
    }
  }
  ASSERT_GE(types.size(), 8u);
  for (const auto& [name, codes] : types)
    EXPECT_GE(codes.size(), 3u) << name << " is used by " << std::string(codes.begin(), codes.end()) << " only";
}

}  // namespace toponav::sim
