// Room graph rule (DESIGN.md Conventions) and layout statistics on small in-memory graphs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "sim/error.h"
#include "sim/room_graph_stats.h"
#include "sim/room_graph.h"

namespace fs = std::filesystem;
using namespace toponav::sim;

namespace {

Viewpoint vp(const std::string& id, int region, char code, bool included = true) {
  Viewpoint v;
  v.id = id;
  v.region_index = region;
  v.region_code = code;
  v.included = included;
  return v;
}

void link(NavGraph& g, int i, int j, bool both_ways = true) {
  g.unobstructed[i][j] = 1;
  if (both_ways) g.unobstructed[j][i] = 1;
}

/// Non-contiguous region indices, an excluded viewpoint, an unlabelled bridge, a one-way
/// link and an isolated viewpoint.
NavGraph fixture_graph() {
  NavGraph g;
  g.viewpoints = {vp("b0", 3, 'b'), vp("b1", 3, 'b'),         vp("h0", 7, 'h'),
                  vp("a0", 12, 'a', false), vp("h1", 20, 'h'), vp("u0", -1, 0),
                  vp("k0", 30, 'k')};
  g.reset_matrices();
  link(g, 0, 1);         // same region: no self-loop
  link(g, 1, 2);         // b–h
  link(g, 3, 2);         // excluded a0: region 12 is a room but gets no edge
  link(g, 4, 2, false);  // one-way h1 → h0 still joins the rooms (files are not symmetrised)
  link(g, 5, 0);         // unlabelled u0 belongs to no room and bridges nothing
  link(g, 5, 4);
  return g;  // k0 (region 30) has no links at all
}

/// `g` with every link both ways, as a connectivity file must be (one-way ones are refused there).
NavGraph both_ways(NavGraph g) {
  for (int i = 0; i < g.size(); ++i)
    for (int j = 0; j < g.size(); ++j)
      if (g.unobstructed[i][j]) g.unobstructed[j][i] = 1;
  return g;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("toponav_test_" + name + "_" +
                                                    std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Writes a graph as a MatterSim building folder (connectivity.json + vp2room_label.json).
void write_building(const NavGraph& g, const fs::path& dir, const std::string& id) {
  fs::create_directories(dir);
  nlohmann::json conn = nlohmann::json::array(), panos = nlohmann::json::object();
  for (int i = 0; i < g.size(); ++i) {
    std::vector<bool> unob(g.size()), vis(g.size(), false);
    for (int j = 0; j < g.size(); ++j) unob[j] = g.unobstructed[i][j];
    conn.push_back({{"image_id", g.viewpoints[i].id},
                    {"pose", {1, 0, 0, i, 0, 1, 0, 0.5, 0, 0, 1, 1.5, 0, 0, 0, 1}},
                    {"included", g.viewpoints[i].included},
                    {"visible", vis},
                    {"unobstructed", unob},
                    {"height", 1.5}});
    if (g.viewpoints[i].region_index >= 0)
      panos[g.viewpoints[i].id] = {{"region_index", std::to_string(g.viewpoints[i].region_index)},
                                   {"region_label", std::string(1, g.viewpoints[i].region_code)},
                                   {"position", {"0", "0", "0"}}};
  }
  std::ofstream(dir / "connectivity.json") << conn.dump();
  std::ofstream(dir / "vp2room_label.json")
      << nlohmann::json{{"label_info", nlohmann::json::object()}, {"pano_info", {{id, panos}}}}.dump();
}

}  // namespace

TEST(RoomGraph, OneNodePerLabelledRegionInIndexOrder) {
  const RoomGraph r(fixture_graph());
  ASSERT_EQ(r.size(), 5);
  const std::vector<int> indices = {3, 7, 12, 20, 30};
  const std::string codes = "bhahk";
  for (int i = 0; i < r.size(); ++i) {
    EXPECT_EQ(r.node(i).region_index, indices[i]);
    EXPECT_EQ(r.node(i).code, codes[i]);
  }
  EXPECT_EQ(r.find(12), 2);
  EXPECT_FALSE(r.find(5).has_value());
  EXPECT_FALSE(r.find(-1).has_value());
}

TEST(RoomGraph, EdgesOnlyBetweenIncludedViewpointsOfDifferentRegions) {
  const RoomGraph r(fixture_graph());
  EXPECT_EQ(r.num_edges(), 2);
  const std::vector<std::pair<int, int>> expected = {{0, 1}, {1, 3}};
  EXPECT_EQ(r.edges(), expected);
  EXPECT_TRUE(r.adjacent(0, 1));
  EXPECT_TRUE(r.adjacent(3, 1));
  EXPECT_FALSE(r.adjacent(0, 3));  // not bridged by the unlabelled viewpoint
  EXPECT_FALSE(r.adjacent(1, 2));  // excluded viewpoint
  EXPECT_EQ(r.neighbours(1), (std::vector<int>{0, 3}));
  const std::vector<int> degrees = {1, 2, 0, 1, 0};
  for (int i = 0; i < r.size(); ++i) EXPECT_EQ(r.degree(i), degrees[i]) << i;
  EXPECT_FALSE(r.connected());
}

TEST(RoomGraph, ManyViewpointLinksMakeOneEdge) {
  NavGraph g;
  g.viewpoints = {vp("a", 1, 'k'), vp("b", 1, 'k'), vp("c", 2, 'd'), vp("d", 2, 'd')};
  g.reset_matrices();
  link(g, 0, 2);
  link(g, 1, 3);
  link(g, 0, 3);
  const RoomGraph r(g);
  EXPECT_EQ(r.size(), 2);
  EXPECT_EQ(r.num_edges(), 1);
  EXPECT_TRUE(r.connected());
}

TEST(RoomGraph, EmptyGraphIsConnected) {
  const RoomGraph r{NavGraph{}};
  EXPECT_EQ(r.size(), 0);
  EXPECT_EQ(r.num_edges(), 0);
  EXPECT_TRUE(r.connected());
}

TEST(LayoutStats, PairKeyIsUnorderedInTableOrder) {
  EXPECT_EQ(pair_key('h', 'b'), "b-h");
  EXPECT_EQ(pair_key('b', 'h'), "b-h");
  EXPECT_EQ(pair_key('B', 'a'), "a-B");
  EXPECT_EQ(pair_key('k', 'k'), "k-k");
}

TEST(LayoutStats, CountsPerRoomPooledOverBuildings) {
  LayoutStats s;
  s.add(RoomGraph(fixture_graph()));
  s.add(RoomGraph(fixture_graph()));
  EXPECT_EQ(s.buildings, 2);
  EXPECT_EQ(s.rooms, 10);
  EXPECT_EQ(s.edges, 4);
  EXPECT_DOUBLE_EQ(s.mean_rooms(), 5.0);
  EXPECT_DOUBLE_EQ(s.mean_degree(), 0.8);  // isolated rooms count
  EXPECT_EQ(s.type_counts, (CountMap{{"a", 2}, {"b", 2}, {"h", 4}, {"k", 2}}));
  EXPECT_EQ(s.pair_counts, (CountMap{{"b-h", 2}, {"h-h", 2}}));
  EXPECT_EQ(s.rooms_histogram, (std::map<int, int64_t>{{5, 2}}));
  EXPECT_EQ(s.degree_histogram, (std::map<int, int64_t>{{0, 4}, {1, 4}, {2, 2}}));
}

TEST(LayoutStats, TotalVariationOfNormalisedCounts) {
  EXPECT_DOUBLE_EQ(total_variation({{"a", 1}, {"b", 3}}, {{"a", 1}, {"b", 3}}), 0.0);
  EXPECT_DOUBLE_EQ(total_variation({{"a", 2}, {"b", 2}}, {{"a", 5}, {"b", 5}}), 0.0);
  EXPECT_DOUBLE_EQ(total_variation({{"a", 1}}, {{"b", 7}}), 1.0);
  EXPECT_DOUBLE_EQ(total_variation({{"a", 1}, {"b", 1}}, {{"a", 1}}), 0.5);
  EXPECT_DOUBLE_EQ(total_variation({}, {}), 0.0);
  EXPECT_DOUBLE_EQ(total_variation({}, {{"a", 1}}), 1.0);
}

TEST(LayoutStats, JsonRoundTrip) {
  const fs::path dir = fresh_dir("stats_json");
  LayoutStats s;
  s.source = "fixture";
  s.add(RoomGraph(fixture_graph()));
  save_layout_stats(s, dir / "stats.json");
  const LayoutStats t = load_layout_stats(dir / "stats.json");
  EXPECT_EQ(t.source, "fixture");
  EXPECT_EQ(t.buildings, s.buildings);
  EXPECT_EQ(t.rooms, s.rooms);
  EXPECT_EQ(t.edges, s.edges);
  EXPECT_EQ(t.type_counts, s.type_counts);
  EXPECT_EQ(t.pair_counts, s.pair_counts);
  EXPECT_EQ(t.rooms_histogram, s.rooms_histogram);
  EXPECT_EQ(t.degree_histogram, s.degree_histogram);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temp
  fs::remove_all(dir);
}

TEST(LayoutStats, BadStatsFileIsOneLineError) {
  const fs::path dir = fresh_dir("stats_bad");
  const std::vector<std::string> bad = {
      "{not json", R"({"format": "other", "version": 1})",
      R"({"format": "toponav-layout-stats", "version": 1, "buildings": 1, "rooms": 2, "edges": 0,
          "type_counts": {"a": 1}, "pair_counts": {}, "rooms_histogram": {}, "degree_histogram": {}})"};
  for (const std::string& text : bad) {
    std::ofstream(dir / "bad.json") << text;
    try {
      load_layout_stats(dir / "bad.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
  fs::remove_all(dir);
}

TEST(LayoutStats, StatsOfBuildingFolderMatchesInMemory) {
  const fs::path dir = fresh_dir("stats_folder");
  NavGraph second;
  second.viewpoints = {vp("x", 0, 'k'), vp("y", 4, 'd'), vp("z", 9, 'l')};
  second.reset_matrices();
  link(second, 0, 1);
  link(second, 1, 2);
  write_building(both_ways(fixture_graph()), dir / "bldg_a", "bldg_a");  // the same rooms and room edges
  write_building(second, dir / "bldg_b", "bldg_b");
  fs::create_directories(dir / ".bldg_c.tmp123");  // an interrupted write is not a building

  const LayoutStats s = stats_of_buildings(dir);
  LayoutStats expected;
  expected.add(RoomGraph(fixture_graph()));
  expected.add(RoomGraph(second));
  EXPECT_EQ(s.buildings, 2);
  EXPECT_EQ(s.rooms, expected.rooms);
  EXPECT_EQ(s.edges, expected.edges);
  EXPECT_EQ(s.type_counts, expected.type_counts);
  EXPECT_EQ(s.pair_counts, expected.pair_counts);
  EXPECT_EQ(s.pair_counts.at("d-k"), 1);
  EXPECT_THROW(stats_of_buildings(dir / "missing"), Error);
  fs::remove_all(dir);
}

TEST(LayoutStats, ComparisonOfEqualStatsHasZeroDistance) {
  const fs::path dir = fresh_dir("stats_compare");
  LayoutStats s;
  s.add(RoomGraph(fixture_graph()));
  const LayoutComparison c = compare_layouts(s, s);
  EXPECT_DOUBLE_EQ(c.tv_types, 0.0);
  EXPECT_DOUBLE_EQ(c.tv_pairs, 0.0);
  EXPECT_DOUBLE_EQ(c.rooms_rel_diff, 0.0);
  EXPECT_DOUBLE_EQ(c.degree_rel_diff, 0.0);
  ASSERT_EQ(c.types.size(), 4u);
  EXPECT_EQ(c.types[0].key, "h");
  EXPECT_DOUBLE_EQ(c.types[0].reference_pct, 40.0);
  const std::string text = format_comparison(c);
  EXPECT_NE(text.find("mean degree"), std::string::npos);
  EXPECT_NE(text.find("b-h"), std::string::npos);

  save_comparison_json(c, dir / "cmp.json");
  const auto j = nlohmann::json::parse(std::ifstream(dir / "cmp.json"));
  EXPECT_DOUBLE_EQ(j.at("tv_types").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j.at("mean_degree").at("reference").get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(j.at("pairs").at("h-h").at("generated_pct").get<double>(), 50.0);
  fs::remove_all(dir);
}

TEST(LayoutStats, DifferentStatsHaveRelativeDifferences) {
  LayoutStats a, b;
  a.add(RoomGraph(fixture_graph()));
  NavGraph g;
  g.viewpoints = {vp("x", 0, 'k'), vp("y", 1, 'd')};
  g.reset_matrices();
  link(g, 0, 1);
  b.add(RoomGraph(g));
  const LayoutComparison c = compare_layouts(a, b);
  EXPECT_DOUBLE_EQ(c.rooms_rel_diff, (5.0 - 2.0) / 2.0);
  EXPECT_DOUBLE_EQ(c.degree_rel_diff, (0.8 - 1.0) / 1.0);
  EXPECT_DOUBLE_EQ(c.tv_pairs, 1.0);
  EXPECT_NEAR(c.tv_types, 0.5 * (0.2 + 0.2 + 0.4 + 0.3 + 0.5), 1e-12);  // a b h k d
}
