// Episodes files (ours and REVERIE's) and the episode generator on generated test buildings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>

#include "app/commands.h"
#include "engine/episode.h"
#include "engine/episode_generator.h"
#include "engine/geodesic.h"
#include "engine/instruction.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/procgen/generator.h"
#include "sim/object_visibility.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav;
using engine::Episode;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "episodes" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Three generated buildings with geometry under `dir`, one folder each.
std::vector<std::string> write_test_buildings(const fs::path& dir) {
  std::vector<std::string> ids;
  for (int k = 0; k < 3; ++k) {
    const sim::Building b = sim::generate_building("test", 11, k, toponav::test::fixture_furniture());
    sim::write_building(b, dir / b.id);
    ids.push_back(b.id);
  }
  return ids;
}

std::vector<int> indices(const sim::NavGraph& g, const std::vector<std::string>& ids) {
  std::vector<int> out;
  for (const std::string& id : ids) {
    const auto i = g.find(id);
    EXPECT_TRUE(i.has_value()) << id;
    out.push_back(i.value_or(-1));
  }
  return out;
}

void expect_hops_are_edges(const sim::NavGraph& g, const std::vector<int>& path) {
  for (size_t i = 1; i < path.size(); ++i) {
    const std::vector<int> nb = g.neighbours(path[i - 1]);
    EXPECT_NE(std::find(nb.begin(), nb.end(), path[i]), nb.end()) << "hop " << i;
  }
}

Episode sample_episode(const std::string& path_id, bool number) {
  Episode e;
  e.scan = "b0";
  e.path_id = path_id;
  e.path_id_is_number = number;
  e.path = {"v0", "v1", "v2"};
  e.heading = 1.2345678901234567;
  e.instructions = {"Go to the kitchen", "Find the kitchen"};
  e.goal_region_label = 'k';
  return e;
}

void expect_same(const Episode& a, const Episode& b) {
  EXPECT_EQ(a.scan, b.scan);
  EXPECT_EQ(a.path_id, b.path_id);
  EXPECT_EQ(a.path_id_is_number, b.path_id_is_number);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.heading, b.heading);  // shortest round-trip doubles: exact
  EXPECT_EQ(a.instructions, b.instructions);
  EXPECT_EQ(a.goal_region_label, b.goal_region_label);
  EXPECT_EQ(a.obj_id, b.obj_id);
  EXPECT_EQ(a.goal_object_class, b.goal_object_class);
  EXPECT_EQ(a.id, b.id);
}

// The error names the file and fits on one line.
void expect_one_line_error(const fs::path& file, const std::string& text, const std::string& problem) {
  spit(file, text);
  try {
    engine::load_episodes(file);
    ADD_FAILURE() << "no error for " << text;
  } catch (const sim::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file.string()), std::string::npos) << m;
    EXPECT_NE(m.find(problem), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

}  // namespace

TEST(Episodes, RoundTripKeepsEveryFieldAndBytes) {
  const fs::path dir = scratch("round_trip");
  Episode area = sample_episode("7", true);
  Episode named = sample_episode("kitchen_run_1", false);
  Episode object = sample_episode("12", true);
  object.goal_region_label = 'a';
  object.obj_id = 31;
  object.goal_object_class = "towel rack";
  object.instructions = {"Go to the bathroom and find the towel rack"};
  object.heading = 0.0;
  const std::vector<Episode> in = {area, named, object};
  engine::save_episodes(in, dir / "e.json");
  const std::vector<Episode> out = engine::load_episodes(dir / "e.json");
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) expect_same(in[i], out[i]);
  engine::save_episodes(out, dir / "again.json");
  EXPECT_EQ(slurp(dir / "e.json"), slurp(dir / "again.json"));
  // path_id keeps its JSON type; no temp files are left behind.
  const std::string text = slurp(dir / "e.json");
  EXPECT_NE(text.find("\"path_id\": 7"), std::string::npos);
  EXPECT_NE(text.find("\"path_id\": \"kitchen_run_1\""), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  EXPECT_EQ(out[0].instr_id(1), "7_1");
}

TEST(Episodes, ReadsReverieFilesAndParsesTheirGoal) {
  const fs::path dir = scratch("reverie");
  // REVERIE's shape: `id`, integer path_id repeated over two targets of one path, objId, no
  // goal_region_label; the first instruction of the second one names no room.
  spit(dir / "REVERIE_fixture.json", R"([
    {"id": "4242_31", "path": ["a1", "b2", "c3"], "objId": 31, "heading": 4.59, "scan": "s1",
     "path_id": 4242, "instructions": ["Go to the bathroom on the second floor and clean the sink",
                                       "Go to the washroom upstairs and wipe the basin"]},
    {"id": "4242_38", "path": ["a1", "b2", "d4"], "objId": 38, "heading": 4.59, "scan": "s1",
     "path_id": 4242, "instructions": ["Pick up the cushion", "Walk into the family room and wipe the lamp"]}
  ])");
  const std::vector<Episode> eps = engine::load_episodes(dir / "REVERIE_fixture.json");
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_EQ(eps[0].path_id, "4242");
  EXPECT_TRUE(eps[0].path_id_is_number);
  EXPECT_EQ(eps[0].id, "4242_31");
  EXPECT_EQ(eps[0].obj_id, 31);
  EXPECT_EQ(eps[0].task(), engine::Task::kObject);
  EXPECT_EQ(eps[0].goal_region_label, 'a');
  EXPECT_EQ(eps[0].goal_object_class, "sink");
  EXPECT_EQ(eps[0].start(), "a1");
  EXPECT_EQ(eps[1].goal_region_label, 'f');  // from the first instruction that names a room
  EXPECT_EQ(eps[0].instr_id(0), "4242_31_0");  // REVERIE's instr_id: path_id repeats
  EXPECT_EQ(eps[1].instr_id(1), "4242_38_1");
  // Written back: integer path_id, id kept, the parsed goal made explicit.
  engine::save_episodes(eps, dir / "ours.json");
  const std::string text = slurp(dir / "ours.json");
  EXPECT_NE(text.find("\"path_id\": 4242"), std::string::npos);
  EXPECT_NE(text.find("\"id\": \"4242_31\""), std::string::npos);
  EXPECT_NE(text.find("\"goal_region_label\": \"a\""), std::string::npos);
  const std::vector<Episode> back = engine::load_episodes(dir / "ours.json");
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < back.size(); ++i) expect_same(eps[i], back[i]);
}

TEST(Episodes, BadFilesGiveOneLineErrorsNamingTheFile) {
  const fs::path f = scratch("bad") / "episodes.json";
  const std::string ok_tail = R"("path": ["v0"], "heading": 0.5, "instructions": ["Go to the kitchen"])";
  expect_one_line_error(f, "[{\"scan\": \"b\", ", "malformed JSON");
  expect_one_line_error(f, "{}", "not a JSON array");
  expect_one_line_error(f, "[]", "holds no episodes");  // eval ran it and printed "SR 0.0"
  expect_one_line_error(f, "[3]", "not an object");
  expect_one_line_error(f, "[{\"path_id\": 1, " + ok_tail + "}]", "lacks 'scan'");
  expect_one_line_error(f, "[{\"scan\": \"b\", " + ok_tail + "}]", "lacks 'path_id'");
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": 1.5, " + ok_tail + "}]", "'path_id'");
  expect_one_line_error(f, R"([{"scan": "b", "path_id": 1, "path": [], "heading": 0, "instructions": ["x"]}])",
                        "'path' is empty");
  expect_one_line_error(f, R"([{"scan": "b", "path_id": 1, "path": "v0", "heading": 0, "instructions": ["x"]}])",
                        "'path' is not an array");
  expect_one_line_error(f, R"([{"scan": "b", "path_id": 1, "path": ["v0"], "heading": "east", "instructions": ["x"]}])",
                        "'heading'");
  expect_one_line_error(f, R"([{"scan": "b", "path_id": 1, "path": ["v0"], "heading": 0, "instructions": [7]}])",
                        "'instructions'");
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": 1, \"objId\": \"66\", " + ok_tail + "}]", "'objId'");
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": 1, \"goal_region_label\": \"q\", " + ok_tail + "}]",
                        "unknown region code 'q'");
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": 1, \"goal_region_label\": \"kk\", " + ok_tail + "}]",
                        "unknown region code");
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": 1, " + ok_tail + "}, {\"scan\": \"b\", \"path_id\": 1, " +
                               ok_tail + "}]",
                        "duplicate path_id 1");
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": 1, \"id\": \"1_2\", " + ok_tail +
                               "}, {\"scan\": \"b\", \"path_id\": 1, \"id\": \"1_2\", " + ok_tail + "}]",
                        "duplicate id '1_2'");
  // found by a hostile-input sweep: each of these was accepted, and lost or misread something
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": \"a/b\", " + ok_tail + "}, {\"scan\": \"b\", \"path_id\": \"a_b\", " +
                               ok_tail + "}]",
                        "would share the trace file a_b_0.json");  // one trace overwrote the other
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": \"ab\\u0000cd\", " + ok_tail + "}]", "control character");
  expect_one_line_error(f, "[{\"scan\": \"../../elsewhere/b\", \"path_id\": 1, " + ok_tail + "}]",
                        "is not a building folder's name");  // a building from outside --buildings
  expect_one_line_error(f, "[{\"scan\": \"..\", \"path_id\": 1, " + ok_tail + "}]", "is not a building folder's name");
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": 18446744073709551615, " + ok_tail + "}]",
                        "out of range");  // read as -1
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": 1, \"objId\": 4294967296, " + ok_tail + "}]",
                        "'objId' is not an object id");  // read as object 0
  expect_one_line_error(f, "[{\"scan\": \"b\", \"path_id\": 1, \"objId\": -1, " + ok_tail + "}]", "'objId'");
  EXPECT_THROW(engine::load_episodes(f.parent_path() / "missing.json"), sim::Error);
}

TEST(Episodes, SaveIsAtomicAndChecksTheFolder) {
  const fs::path dir = scratch("atomic");
  spit(dir / "e.json", "old");
  engine::save_episodes({sample_episode("1", true)}, dir / "e.json");
  EXPECT_EQ(engine::load_episodes(dir / "e.json").size(), 1u);
  EXPECT_THROW(engine::save_episodes({}, dir / "no_such_folder" / "e.json"), sim::Error);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(EpisodeGenerator, AreaEpisodesAreShortestPathsOutOfTheGoalType) {
  const fs::path dir = scratch("area");
  write_test_buildings(dir / "buildings");
  const auto sites = engine::load_episode_sites(dir / "buildings", engine::Task::kArea);
  ASSERT_EQ(sites.size(), 3u);
  const std::vector<Episode> eps = engine::generate_episodes(sites, engine::Task::kArea, 5, 150);
  ASSERT_EQ(eps.size(), 150u);
  std::map<std::string, sim::Building> buildings;
  std::set<std::string> scans;
  std::set<char> goals;
  for (size_t k = 0; k < eps.size(); ++k) {
    const Episode& e = eps[k];
    SCOPED_TRACE("episode " + std::to_string(k));
    if (!buildings.count(e.scan)) buildings[e.scan] = sim::load_building(dir / "buildings" / e.scan, false);
    const sim::NavGraph& g = buildings[e.scan].nav;
    EXPECT_EQ(e.path_id, std::to_string(k));
    EXPECT_EQ(e.task(), engine::Task::kArea);
    EXPECT_GE(e.heading, 0.0);
    EXPECT_LT(e.heading, 2.0 * std::numbers::pi);
    const std::vector<int> path = indices(g, e.path);
    ASSERT_FALSE(path.empty());
    EXPECT_NE(g.viewpoints[path.front()].region_code, e.goal_region_label);  // never starts in the goal type
    EXPECT_EQ(g.viewpoints[path.back()].region_code, e.goal_region_label);
    expect_hops_are_edges(g, path);
    EXPECT_EQ(path, engine::shortest_path(g, path.front(), engine::viewpoints_of_type(g, e.goal_region_label)));
    ASSERT_GE(e.instructions.size(), 1u);
    ASSERT_LE(e.instructions.size(), 3u);
    for (const std::string& text : e.instructions) EXPECT_EQ(engine::parse_instruction(text).room, e.goal_region_label) << text;
    scans.insert(e.scan);
    goals.insert(e.goal_region_label);
  }
  EXPECT_EQ(scans.size(), 3u);
  EXPECT_GE(goals.size(), 8u);
}

TEST(EpisodeGenerator, SameSeedSameBytesAndCountPrefix) {
  const fs::path dir = scratch("determinism");
  write_test_buildings(dir / "buildings");
  for (const engine::Task task : {engine::Task::kArea, engine::Task::kObject}) {
    const auto sites_a = engine::load_episode_sites(dir / "buildings", task);
    const auto sites_b = engine::load_episode_sites(dir / "buildings", task);
    engine::save_episodes(engine::generate_episodes(sites_a, task, 9, 80), dir / "a.json");
    engine::save_episodes(engine::generate_episodes(sites_b, task, 9, 80), dir / "b.json");
    EXPECT_EQ(slurp(dir / "a.json"), slurp(dir / "b.json"));
    std::vector<Episode> longer = engine::generate_episodes(sites_a, task, 9, 200);
    longer.resize(80);
    engine::save_episodes(longer, dir / "prefix.json");
    EXPECT_EQ(slurp(dir / "a.json"), slurp(dir / "prefix.json"));
    engine::save_episodes(engine::generate_episodes(sites_a, task, 10, 80), dir / "other_seed.json");
    EXPECT_NE(slurp(dir / "a.json"), slurp(dir / "other_seed.json"));
  }
}

TEST(EpisodeGenerator, ObjectEpisodesEndNearAViewpointSeeingTheTarget) {
  const fs::path dir = scratch("object");
  write_test_buildings(dir / "buildings");
  const auto sites = engine::load_episode_sites(dir / "buildings", engine::Task::kObject);
  const std::vector<Episode> eps = engine::generate_episodes(sites, engine::Task::kObject, 3, 60);
  std::map<std::string, sim::Building> buildings;
  std::map<std::string, std::vector<std::vector<int>>> visible;
  for (size_t k = 0; k < eps.size(); ++k) {
    const Episode& e = eps[k];
    SCOPED_TRACE("episode " + std::to_string(k));
    if (!buildings.count(e.scan)) {
      buildings[e.scan] = sim::load_building(dir / "buildings" / e.scan, true);
      visible[e.scan] = sim::visible_objects(buildings[e.scan]);
    }
    const sim::Building& b = buildings[e.scan];
    ASSERT_TRUE(e.obj_id.has_value());
    EXPECT_EQ(e.task(), engine::Task::kObject);
    const auto obj = std::find_if(b.objects.begin(), b.objects.end(), [&](const sim::Object& o) { return o.id == *e.obj_id; });
    ASSERT_NE(obj, b.objects.end());
    EXPECT_EQ(e.goal_object_class, obj->cls);
    EXPECT_EQ(e.goal_region_label, b.region_code(obj->region));
    const std::vector<int> path = indices(b.nav, e.path);
    EXPECT_NE(b.nav.viewpoints[path.front()].region_code, e.goal_region_label);
    expect_hops_are_edges(b.nav, path);
    const std::vector<int> seeing = sim::viewpoints_seeing(visible[e.scan], *e.obj_id);
    ASSERT_FALSE(seeing.empty());
    double nearest = 1e9;
    for (int s : seeing) nearest = std::min(nearest, (b.nav.viewpoints[path.back()].position - b.nav.viewpoints[s].position).norm());
    EXPECT_LE(nearest, engine::kObjectSuccessRadius);
    EXPECT_EQ(path, engine::shortest_path(b.nav, path.front(), engine::object_success_viewpoints(b.nav, seeing)));
    EXPECT_GE(path.size(), 2u);  // never starts at a success location
    for (const std::string& text : e.instructions) {
      const engine::InstructionGoal g = engine::parse_instruction(text);
      EXPECT_EQ(g.room, e.goal_region_label) << text;
      EXPECT_EQ(g.object, e.goal_object_class) << text;
    }
  }
}

TEST(EpisodeGenerator, ObjectTaskRefusesGraphOnlyBuildings) {
  const fs::path dir = scratch("graph_only");
  sim::Building b = sim::generate_building("test", 11, 0, toponav::test::fixture_furniture());
  b.mesh.reset();
  sim::write_building(b, dir / "buildings" / b.id);
  EXPECT_FALSE(engine::load_episode_sites(dir / "buildings", engine::Task::kArea).empty());
  try {
    engine::load_episode_sites(dir / "buildings", engine::Task::kObject);
    ADD_FAILURE() << "no error";
  } catch (const sim::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(b.id), std::string::npos) << m;
    EXPECT_NE(m.find("graph-only"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_THROW(engine::load_episode_sites(dir / "missing", engine::Task::kArea), sim::Error);
  fs::create_directories(dir / "empty");
  EXPECT_THROW(engine::load_episode_sites(dir / "empty", engine::Task::kArea), sim::Error);
}

TEST(EpisodeGenerator, SuccessViewpointsAreWithinTheRadius) {
  sim::NavGraph g;
  for (int i = 0; i < 4; ++i) {
    sim::Viewpoint v;
    v.id = "v" + std::to_string(i);
    v.position = {2.0 * i, 0.0, 1.5};
    g.viewpoints.push_back(v);
  }
  g.viewpoints[3].included = false;
  g.reset_matrices();
  EXPECT_EQ(engine::object_success_viewpoints(g, {0}), (std::vector<int>{0, 1}));
  EXPECT_EQ(engine::object_success_viewpoints(g, {1}), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(engine::object_success_viewpoints(g, {3}), std::vector<int>{2});  // never ends on an excluded one
}

TEST(EpisodesCommand, WritesAnEpisodesFile) {
  const fs::path dir = scratch("command");
  write_test_buildings(dir / "buildings");
  app::EpisodesArgs a;
  a.buildings = (dir / "buildings").string();
  a.task = "object";
  a.count = 25;
  a.seed = 4;
  a.out = (dir / "episodes.json").string();
  EXPECT_EQ(app::cmd_episodes(a), 0);
  const std::vector<Episode> eps = engine::load_episodes(dir / "episodes.json");
  ASSERT_EQ(eps.size(), 25u);
  EXPECT_TRUE(eps.front().obj_id.has_value());
  a.out = (dir / "missing_folder" / "episodes.json").string();
  EXPECT_THROW(app::cmd_episodes(a), sim::Error);
  a.out = (dir / "episodes.json").string();
  a.task = "tour";
  EXPECT_THROW(app::cmd_episodes(a), sim::Error);
}
