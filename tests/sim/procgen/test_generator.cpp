// The generator: determinism, split/seed/k independence, structure, navigability, budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "app/commands.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/procgen/generator.h"
#include "sim/room_graph_stats.h"
#include "app/resources.h"
#include "sim/navigability.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "generator" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out[fs::relative(e.path(), root).string()] = slurp(e.path());
  return out;
}

}  // namespace

TEST(Generator, SameSplitSeedKGivesByteIdenticalFiles) {
  const fs::path a = scratch("same_a"), b = scratch("same_b");
  sim::write_building(sim::generate_building("train", 7, 3, toponav::test::fixture_furniture()), a);
  sim::write_building(sim::generate_building("train", 7, 3, toponav::test::fixture_furniture()), b);
  const auto ta = tree(a), tb = tree(b);
  ASSERT_EQ(ta.size(), 4u);  // connectivity, vp2room_label, building.json, mesh.glb
  EXPECT_TRUE(ta == tb);
}

TEST(Generator, DependsOnlyOnItsArgumentsAndTheExplicitFurniture) {
  // The generator's one input besides (split, seed, k) is the library passed in: a bogus
  // environment, and a second library loaded from the same config, change nothing.
  const fs::path a = scratch("env_a"), b = scratch("env_b"), c = scratch("env_c");
  sim::write_building(sim::generate_building("test", 2, 1, toponav::test::fixture_furniture()), a);
  const char* vars[] = {"HOME", "XDG_CACHE_HOME", "TOPONAV_FURNITURE_CACHE", "TOPONAV_FURNITURE_CATALOGUE",
                        "TOPONAV_RESOURCES"};
  std::map<std::string, std::string> saved;
  for (const char* v : vars) {
    if (const char* old = std::getenv(v)) saved[v] = old;
    ::setenv(v, "/nonexistent/bogus", 1);
  }
  const sim::FurnitureLibrary again = sim::FurnitureLibrary::load(toponav::test::fixture_furniture_config());
  const sim::Building bb = sim::generate_building("test", 2, 1, again);
  sim::write_building(bb, b);
  sim::write_building(sim::generate_building("test", 2, 1, toponav::test::fixture_furniture()), c);
  for (const char* v : vars) {
    if (saved.count(v)) ::setenv(v, saved[v].c_str(), 1);
    else ::unsetenv(v);
  }
  const auto ta = tree(a);
  ASSERT_EQ(ta.size(), 4u);
  EXPECT_TRUE(ta == tree(b));
  EXPECT_TRUE(ta == tree(c));
  EXPECT_EQ(bb.mesh->textures, again.textures());  // its textures resolve where its furniture came from
}

TEST(Generator, CountPrefixIsByteIdenticalAndFolderHoldsOnlyBuildings) {
  const fs::path two = scratch("count2"), three = scratch("count3");
  app::GenArgs g;
  g.split = "val";
  g.seed = 11;
  g.quiet = true;
  g.count = 2;
  g.out = two.string();
  ASSERT_EQ(app::cmd_gen(g), 0);
  g.count = 3;
  g.out = three.string();
  ASSERT_EQ(app::cmd_gen(g), 0);
  std::set<std::string> in_two, in_three;
  for (const auto& e : fs::directory_iterator(two)) {
    ASSERT_TRUE(e.is_directory()) << e.path();
    in_two.insert(e.path().filename().string());
  }
  for (const auto& e : fs::directory_iterator(three)) in_three.insert(e.path().filename().string());
  ASSERT_EQ(in_two.size(), 2u);
  ASSERT_EQ(in_three.size(), 3u);
  for (const std::string& id : in_two) {
    ASSERT_TRUE(in_three.count(id)) << id;
    EXPECT_TRUE(tree(two / id) == tree(three / id)) << id;
  }
  // nothing beside the output folder is left behind
  for (const auto& e : fs::directory_iterator(two.parent_path()))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

TEST(Generator, IdsDependOnSplitSeedAndK) {
  std::set<std::string> ids;
  for (const char* split : {"train", "val", "test"})
    for (uint64_t seed : {0, 1})
      for (int k = 0; k < 20; ++k) ids.insert(sim::generated_building_id(split, seed, k));
  EXPECT_EQ(ids.size(), 3u * 2u * 20u);
  EXPECT_EQ(sim::generated_building_id("test", 5, 9), sim::generated_building_id("test", 5, 9));
}

TEST(Generator, DefaultCountsMirrorMp3d) {
  EXPECT_EQ(sim::default_split_count("train"), 61);
  EXPECT_EQ(sim::default_split_count("val"), 11);
  EXPECT_EQ(sim::default_split_count("test"), 18);
  EXPECT_THROW(sim::default_split_count("dev"), sim::Error);
}

TEST(Generator, BuildingsAreConnectedMultiFloorAndFurnished) {
  int multi_floor = 0, halls = 0, stair_vps_high = 0;
  std::vector<double> edge_lengths;
  const int n = 12;
  for (int k = 0; k < n; ++k) {
    const sim::Building b = sim::generate_building("test", 3, k, toponav::test::fixture_furniture());
    EXPECT_TRUE(sim::navigation_connected(b.nav)) << b.id;
    EXPECT_TRUE(sim::every_region_has_viewpoint(b)) << b.id;
    ASSERT_GE(b.floors.size(), 1u);
    ASSERT_LE(b.floors.size(), 3u);
    multi_floor += b.floors.size() > 1;
    for (const auto& r : b.regions) halls += r.code == 'h';
    EXPECT_FALSE(b.objects.empty());
    for (const auto& o : b.objects) {
      const sim::Region* r = b.find_region(o.region);
      ASSERT_NE(r, nullptr);
      // furniture stands inside its room
      EXPECT_TRUE((o.box.min.head<2>().array() >= r->box.min.head<2>().array() - 1e-6).all()) << o.cls;
      EXPECT_TRUE((o.box.max.head<2>().array() <= r->box.max.head<2>().array() + 1e-6).all()) << o.cls;
    }
    for (const auto& v : b.nav.viewpoints) {
      EXPECT_NEAR(v.height, 1.5, 1e-9);
      if (v.region_code == 's' && v.position.z() > 2.5 && v.position.z() < 4.0) ++stair_vps_high;
      // viewpoints stand on free floor: not inside furniture
      for (const auto& o : b.objects)
        EXPECT_FALSE(o.box.contains(v.position - Eigen::Vector3d(0, 0, 1.0))) << o.cls;
    }
    for (int i = 0; i < b.nav.size(); ++i)
      for (int j : b.nav.neighbours(i))
        if (j > i) edge_lengths.push_back((b.nav.viewpoints[i].position - b.nav.viewpoints[j].position).norm());
  }
  EXPECT_GE(multi_floor, n / 3);
  EXPECT_GE(halls, 2 * n) << "several hallway regions per building";
  EXPECT_GT(stair_vps_high, 0) << "viewpoints part-way up the flights";
  std::sort(edge_lengths.begin(), edge_lengths.end());
  const double median = edge_lengths[edge_lengths.size() / 2];
  EXPECT_GE(median, 1.5);
  EXPECT_LE(median, 2.5);
}

TEST(Generator, SizeBudget) {
  const fs::path dir = scratch("budget");
  sim::write_building(sim::generate_building("train", 0, 5, toponav::test::fixture_furniture()), dir);
  uintmax_t bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) bytes += e.file_size();
  EXPECT_LT(bytes, 20u * 1024 * 1024);
}

// The generated layouts carry the real MP3D statistics (reference: the 61 train scans, read from
// the shared data, never from the repository). Counted from the written files.
TEST(Generator, LayoutStatisticsMatchTheRealOnes) {
  const fs::path mp3d = std::getenv("TOPONAV_MP3D") ? fs::path(std::getenv("TOPONAV_MP3D"))
                                                     : (app::resources_dir() / ".." / ".." / "shared" / "mp3d").lexically_normal();
  if (!fs::is_directory(mp3d / "connectivity"))
    GTEST_SKIP() << "the real MP3D data is not here (" << mp3d << "); it is not shipped";
  const sim::LayoutStats reference = sim::mp3d_reference_stats(mp3d);
  ASSERT_EQ(reference.buildings, 61);
  // Sets of 20 (the scale at which real samples already scatter around 0.10 / 0.23) on several
  // seeds, then all of them pooled.
  const fs::path root = scratch("stats");
  for (uint64_t seed : {9001, 9002, 9003}) {
    app::GenArgs g;
    g.split = "train";
    g.seed = seed;
    g.count = 20;
    g.quiet = true;
    g.out = (root / std::to_string(seed)).string();
    ASSERT_EQ(app::cmd_gen(g), 0);
    const auto cmp = sim::compare_layouts(sim::stats_of_buildings(g.out), reference);
    EXPECT_LE(cmp.tv_types, 0.15) << "seed " << seed;
    EXPECT_LE(cmp.tv_pairs, 0.30) << "seed " << seed;
    EXPECT_LE(std::abs(cmp.rooms_rel_diff), 0.25) << "seed " << seed;
    EXPECT_LE(std::abs(cmp.degree_rel_diff), 0.25) << "seed " << seed;
  }
  sim::LayoutStats pooled;
  for (uint64_t seed : {9001, 9002, 9003}) {
    const sim::LayoutStats s = sim::stats_of_buildings(root / std::to_string(seed));
    pooled.buildings += s.buildings;
    pooled.rooms += s.rooms;
    pooled.edges += s.edges;
    for (const auto& [k, v] : s.type_counts) pooled.type_counts[k] += v;
    for (const auto& [k, v] : s.pair_counts) pooled.pair_counts[k] += v;
    for (const auto& [k, v] : s.rooms_histogram) pooled.rooms_histogram[k] += v;
    for (const auto& [k, v] : s.degree_histogram) pooled.degree_histogram[k] += v;
  }
  const auto cmp = sim::compare_layouts(pooled, reference);
  EXPECT_LE(cmp.tv_types, 0.15);
  EXPECT_LE(cmp.tv_pairs, 0.28);  // 60 layouts; the docs' figure (≤ 0.25) is on ≥ 100
  // every MP3D code with ≥ 1 % of the real rooms is generated
  for (const auto& [code, n] : reference.type_counts)
    if (n >= 0.01 * reference.rooms) { EXPECT_GT(pooled.type_counts[code], 0) << code; }
}
