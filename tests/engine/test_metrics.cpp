// Metrics on hand-computed examples: a tiny graph-only building for room goals, a tiny building
// with a mesh for object goals, the results files' round trip and `toponav diff`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "engine/eval_run.h"
#include "engine/geodesic.h"
#include "engine/metrics.h"
#include "engine/results_io.h"
#include "sim/error.h"
#include "sim/procgen/generator.h"
#include "sim/object_visibility.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav;
using namespace toponav::engine;
namespace fs = std::filesystem;

namespace {

struct Vp {
  const char* id;
  double x, y;
  int region;
  char code;
};

sim::Building make_building(const std::vector<Vp>& vps, const std::vector<std::pair<int, int>>& edges) {
  sim::Building b;
  b.id = "tiny";
  for (const Vp& v : vps) {
    sim::Viewpoint p;
    p.id = v.id;
    p.position = {v.x, v.y, 1.5};
    p.region_index = v.region;
    p.region_code = v.code;
    b.nav.viewpoints.push_back(p);
  }
  b.nav.reset_matrices();
  for (auto [i, j] : edges) b.nav.unobstructed[i][j] = b.nav.unobstructed[j][i] = 1;
  return b;
}

// Room goals. A hall (v0 start, v1), the near kitchen (v2, v3) 4 m away, a bedroom (v4) off the
// hall leading to a far kitchen (v5, 8 m away), and v6 past the near kitchen in no region.
//
//   v5 (2,6) k, region 3
//   |
//   v4 (2,3) b, region 2
//   |
//   v0 (0,0) ── v1 (2,0) ── v2 (4,0) ── v3 (6,0) ── v6 (8,0) no region
//      hall, region 0       kitchen, region 1
const sim::Building& rooms() {
  static const sim::Building b = make_building(
      {{"v0", 0, 0, 0, 'h'}, {"v1", 2, 0, 0, 'h'}, {"v2", 4, 0, 1, 'k'}, {"v3", 6, 0, 1, 'k'},
       {"v4", 2, 3, 2, 'b'}, {"v5", 2, 6, 3, 'k'}, {"v6", 8, 0, -1, 0}},
      {{0, 1}, {1, 2}, {2, 3}, {1, 4}, {4, 5}, {3, 6}});
  return b;
}

Episode kitchen_episode() {
  Episode e;
  e.scan = "tiny";
  e.path_id = "1";
  e.path = {"v0", "v1", "v2"};
  e.instructions = {"go to the kitchen"};
  e.goal_region_label = 'k';
  return e;
}

Outcome score(const sim::Building& b, const Episode& e, std::vector<int> t, bool stopped,
              std::optional<int> pred = std::nullopt) {
  static std::map<const sim::Building*, std::unique_ptr<ScoringContext>> contexts;
  auto& ctx = contexts[&b];
  if (!ctx) ctx = std::make_unique<ScoringContext>(b);
  return score_episode(*ctx, e, {"x_0", std::move(t), stopped, pred});
}

using Tags = std::vector<std::string>;

}  // namespace

TEST(Metrics, TeacherRunScoresFull) {
  const Episode e = kitchen_episode();
  std::vector<int> t;
  for (const auto& id : e.path) t.push_back(*rooms().nav.find(id));
  const Outcome o = score_episode(rooms(), e, {"1_0", t, true, std::nullopt});
  EXPECT_TRUE(o.success);
  EXPECT_TRUE(o.oracle_success);
  EXPECT_EQ(o.steps, 2);
  EXPECT_DOUBLE_EQ(o.path_length, 4.0);
  EXPECT_EQ(o.stop_viewpoint, "v2");
  EXPECT_EQ(o.stop_region, 1);
  EXPECT_EQ(o.stop_type, 'k');
  EXPECT_EQ(o.goal, 'k');
  EXPECT_DOUBLE_EQ(o.nav_error, 0.0);
  EXPECT_EQ(o.tags, Tags{});
  const Metrics m = aggregate({o});
  EXPECT_DOUBLE_EQ(m.sr, 100.0);
  EXPECT_DOUBLE_EQ(m.spl, 100.0);
  EXPECT_DOUBLE_EQ(m.spl_nearest, 100.0);
  EXPECT_DOUBLE_EQ(m.osr, 100.0);
}

TEST(Metrics, SplMeasuresToTheStopRegionAndSplNearestToTheNearestGoal) {
  // The far kitchen: a shortest path to its region (8 m), twice the way to the nearest kitchen.
  const Outcome o = score(rooms(), kitchen_episode(), {0, 1, 4, 5}, true);
  EXPECT_TRUE(o.success);
  EXPECT_DOUBLE_EQ(o.path_length, 8.0);
  EXPECT_DOUBLE_EQ(o.shortest_to_stop_region, 8.0);
  EXPECT_DOUBLE_EQ(o.shortest_to_goal, 4.0);
  const Metrics m = aggregate({o});
  EXPECT_DOUBLE_EQ(m.spl, 100.0);
  EXPECT_DOUBLE_EQ(m.spl_nearest, 50.0);
}

TEST(Metrics, TimeoutScoresTheFinalViewpoint) {
  // Out of steps inside the kitchen: a success (R2R convention), still tagged timeout.
  const Outcome in = score(rooms(), kitchen_episode(), {0, 1, 2, 3, 2}, false);
  EXPECT_TRUE(in.success);
  EXPECT_FALSE(in.stopped);
  EXPECT_EQ(in.tags, Tags{"timeout"});
  EXPECT_DOUBLE_EQ(aggregate({in}).spl, 50.0);  // ℓ 4 m, p 8 m
  // Out of steps back in the hall after passing the kitchen.
  const Outcome out = score(rooms(), kitchen_episode(), {0, 1, 2, 1, 0}, false);
  EXPECT_FALSE(out.success);
  EXPECT_TRUE(out.oracle_success);
  EXPECT_EQ(out.stop_viewpoint, "v0");
  EXPECT_DOUBLE_EQ(out.nav_error, 4.0);
  EXPECT_EQ(out.tags, (Tags{"timeout", "missed_goal"}));
}

TEST(Metrics, WrongRoomStop) {
  const Outcome o = score(rooms(), kitchen_episode(), {0, 1, 4}, true);
  EXPECT_FALSE(o.success);
  EXPECT_FALSE(o.oracle_success);
  EXPECT_EQ(o.stop_type, 'b');
  EXPECT_DOUBLE_EQ(o.nav_error, 3.0);  // v4 → v5, not back to the near kitchen (5 m)
  EXPECT_EQ(o.tags, Tags{"wrong_room_stop"});
}

TEST(Metrics, StopOutsideAnyRegion) {
  const Outcome o = score(rooms(), kitchen_episode(), {0, 1, 2, 3, 6}, true);
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.stop_region, -1);
  EXPECT_EQ(o.stop_type, 0);
  EXPECT_EQ(o.tags, (Tags{"wrong_room_stop", "missed_goal"}));
  const Metrics m = aggregate({o});
  EXPECT_EQ(m.stop_confusion.at('k').at('-'), 1);
  EXPECT_DOUBLE_EQ(m.wrong_room_rate, 100.0);
  EXPECT_DOUBLE_EQ(m.wrong_room_stop_rate, 100.0);
}

TEST(Metrics, LoopIsAViewpointEnteredThreeTimes) {
  auto tags = [](std::vector<int> t) { return score(rooms(), kitchen_episode(), std::move(t), true).tags; };
  EXPECT_EQ(tags({0, 1, 0, 1, 0}), (Tags{"wrong_room_stop", "loop"}));  // the start counts once
  EXPECT_EQ(tags({0, 1, 0, 1}), Tags{"wrong_room_stop"});               // twice each
  EXPECT_EQ(tags({0, 0, 0, 1}), Tags{"wrong_room_stop"});               // staying is not entering
  EXPECT_EQ(tags({0, 1, 4, 1, 2, 1, 2}), (Tags{"loop"}));               // v1 three times
}

TEST(Metrics, AggregateOnHandComputedRuns) {
  const Episode e = kitchen_episode();
  const std::vector<Outcome> os = {
      score(rooms(), e, {0, 1, 2}, true),           // success, SPL 1, spl_nearest 1
      score(rooms(), e, {0, 1, 4, 5}, true),        // success, SPL 1, spl_nearest 0.5
      score(rooms(), e, {0, 1, 4}, true),           // wrong-room stop, nav error 3
      score(rooms(), e, {0, 1, 2, 1, 0}, false),    // timeout after passing the goal, nav error 4
  };
  const Metrics m = aggregate(os);
  EXPECT_EQ(m.episodes, 4);
  EXPECT_DOUBLE_EQ(m.sr, 50.0);
  EXPECT_DOUBLE_EQ(m.osr, 75.0);
  EXPECT_DOUBLE_EQ(m.spl, 50.0);
  EXPECT_DOUBLE_EQ(m.spl_nearest, 37.5);
  EXPECT_DOUBLE_EQ(m.rgs, 50.0);  // room goals: nothing to ground
  EXPECT_DOUBLE_EQ(m.rgspl, 50.0);
  EXPECT_DOUBLE_EQ(m.nav_error, 1.75);
  EXPECT_DOUBLE_EQ(m.wrong_room_rate, 100.0);      // both failures end outside a kitchen
  EXPECT_DOUBLE_EQ(m.wrong_room_stop_rate, 50.0);  // one of them chose STOP there
  EXPECT_EQ(m.stop_confusion.at('k'), (std::map<char, int>{{'b', 1}, {'h', 1}, {'k', 2}}));
  EXPECT_EQ(m.tags, (std::map<std::string, int>{{"wrong_room_stop", 1}, {"timeout", 1},
                                                 {"right_type_wrong_room", 0}, {"missed_goal", 1},
                                                 {"missed_object", 0}, {"loop", 0}}));
}

TEST(Metrics, EmptyAndBadInput) {
  const Metrics m = aggregate({});
  EXPECT_EQ(m.episodes, 0);
  EXPECT_TRUE(std::isnan(m.sr));  // a mean over no entries, not "every entry failed"
  EXPECT_TRUE(std::isnan(m.spl));
  EXPECT_EQ(m.wrong_room_stop_rate, 0.0);  // a share of no failures stays 0
  EXPECT_EQ(m.tags.size(), kFailureTags.size());
  EXPECT_THROW(score(rooms(), kitchen_episode(), {}, true), std::invalid_argument);
  EXPECT_THROW(score(rooms(), kitchen_episode(), {0, 99}, true), std::invalid_argument);
}

namespace {

// Object goals. Hall v0 (start), v1; bedroom (region 1) v2 sees the bed (object 7); v3 in the
// same bedroom, 2.5 m from v2 but behind a wall; v5 far into that bedroom; v4 in another bedroom
// (region 2). Success locations of the bed: v2 and v3.
//
//   v4 (0,8) b, region 2          v5 (7,6) b
//   |                             |
//   |                        v3 (7,2.5) b  ▌wall x=8..8.2, y=1..4
//   |                             |
//   v0 (0,0) ── v1 (3.5,0) ── v2 (7,0) b ···· bed (10,0)      lamp (7,-2) seen from v2
sim::Building make_object_building() {
  sim::Building b = make_building({{"v0", 0, 0, 0, 'h'}, {"v1", 3.5, 0, 0, 'h'}, {"v2", 7, 0, 1, 'b'},
                                   {"v3", 7, 2.5, 1, 'b'}, {"v4", 0, 8, 2, 'b'}, {"v5", 7, 6, 1, 'b'}},
                                  {{0, 1}, {1, 2}, {2, 3}, {0, 4}, {3, 5}});
  b.regions = {{0, 'h', 0, {}}, {1, 'b', 0, {}}, {2, 'b', 0, {}}};
  sim::Object bed{7, "bed", 1, {{9.5, -0.5, 0.0}, {10.5, 0.5, 1.0}}};
  sim::Object lamp{8, "lamp", 1, {{6.7, -2.3, 0.0}, {7.3, -1.7, 1.2}}};
  b.objects = {bed, lamp};
  sim::TriangleMesh mesh;
  const int mat = mesh.material("white", Eigen::Vector3f::Constant(0.8f));
  mesh.add_box(bed.box, 1, bed.id, mat);
  mesh.add_box(lamp.box, 1, lamp.id, mat);
  mesh.add_box({{8.0, 1.0, 0.0}, {8.2, 4.0, 2.5}}, 1, -1, mat);
  b.mesh = std::move(mesh);
  return b;
}

const sim::Building& objects() {
  static const sim::Building b = make_object_building();
  return b;
}

Episode bed_episode() {
  Episode e;
  e.scan = "tiny";
  e.path_id = "o1";
  e.path = {"v0", "v1", "v2"};
  e.instructions = {"go to the bedroom and find the bed"};
  e.goal_region_label = 'b';
  e.obj_id = 7;
  e.goal_object_class = "bed";
  return e;
}

}  // namespace

TEST(Metrics, ObjectSuccessLocations) {
  const auto visible = sim::visible_objects(objects());
  EXPECT_EQ(visible[2], (std::vector<int>{7, 8}));
  EXPECT_EQ(visible[3], std::vector<int>{8});  // the wall hides the bed, not the lamp
  const ScoringContext ctx(objects(), visible);
  EXPECT_EQ(ctx.object_success(7), (std::vector<uint8_t>{0, 0, 1, 1, 0, 0}));
  EXPECT_DOUBLE_EQ(ctx.to_object(7)[0], 7.0);
  EXPECT_EQ(ctx.object_success(99), std::vector<uint8_t>(6, 0));
  EXPECT_TRUE(std::isinf(ctx.to_object(99)[0]));
  Episode e = bed_episode();
  e.goal_region_label = 0;
  EXPECT_EQ(goal_type(objects(), e), 'b');  // from the target's region
}

TEST(Metrics, ObjectGoalOutcomes) {
  const Episode e = bed_episode();
  const Outcome seen = score(objects(), e, {0, 1, 2}, true, 7);
  EXPECT_TRUE(seen.success);
  EXPECT_TRUE(seen.grounded);
  EXPECT_EQ(seen.goal_object, 7);
  EXPECT_EQ(seen.tags, Tags{});

  const Outcome near = score(objects(), e, {0, 1, 2, 3}, true);  // within 3 m, nothing grounded
  EXPECT_TRUE(near.success);
  EXPECT_FALSE(near.grounded);
  EXPECT_DOUBLE_EQ(near.shortest_to_stop_region, 7.0);  // to v2, the nearest success location
  EXPECT_DOUBLE_EQ(near.shortest_to_goal, 7.0);
  EXPECT_DOUBLE_EQ(near.path_length, 9.5);
  EXPECT_EQ(near.tags, Tags{"missed_object"});

  const Outcome wrong_object = score(objects(), e, {0, 1, 2}, true, 8);
  EXPECT_TRUE(wrong_object.success);
  EXPECT_FALSE(wrong_object.grounded);
  EXPECT_EQ(wrong_object.tags, Tags{"missed_object"});

  const Outcome other_bedroom = score(objects(), e, {0, 4}, true);
  EXPECT_FALSE(other_bedroom.success);
  EXPECT_DOUBLE_EQ(other_bedroom.nav_error, 0.0);  // a goal-type viewpoint
  EXPECT_EQ(other_bedroom.tags, Tags{"right_type_wrong_room"});

  const Outcome too_far = score(objects(), e, {0, 1, 2, 3, 5}, true);
  EXPECT_FALSE(too_far.success);
  EXPECT_TRUE(too_far.oracle_success);
  EXPECT_EQ(too_far.tags, (Tags{"right_type_wrong_room", "missed_goal"}));

  const Outcome hall = score(objects(), e, {0, 1}, true, 8);
  EXPECT_FALSE(hall.success);
  EXPECT_DOUBLE_EQ(hall.nav_error, 3.5);
  EXPECT_EQ(hall.tags, Tags{"wrong_room_stop"});

  const Outcome timeout = score(objects(), e, {0, 1, 2}, false);
  EXPECT_TRUE(timeout.success);
  EXPECT_EQ(timeout.tags, (Tags{"timeout", "missed_object"}));

  const Metrics m = aggregate({seen, other_bedroom, hall});
  EXPECT_DOUBLE_EQ(m.sr, 100.0 / 3);
  EXPECT_DOUBLE_EQ(m.rgs, 100.0 / 3);
  EXPECT_DOUBLE_EQ(m.wrong_room_rate, 50.0);  // the other bedroom is the goal's type
  EXPECT_DOUBLE_EQ(m.wrong_room_stop_rate, 50.0);
  const Metrics g = aggregate({seen, near, wrong_object});
  EXPECT_DOUBLE_EQ(g.sr, 100.0);
  EXPECT_DOUBLE_EQ(g.rgs, 100.0 / 3);
  EXPECT_DOUBLE_EQ(g.spl, 100.0 * (1.0 + 7.0 / 9.5 + 1.0) / 3);
  EXPECT_DOUBLE_EQ(g.rgspl, 100.0 / 3);
}

TEST(Metrics, ObjectGoalsOnAGeneratedBuilding) {
  const sim::Building b = sim::generate_building("test", 4, 1, toponav::test::fixture_furniture());
  const auto visible = sim::visible_objects(b);
  const ScoringContext ctx(b, visible);
  int checked = 0;
  for (const sim::Object& obj : b.objects) {
    const std::vector<int> seeing = sim::viewpoints_seeing(visible, obj.id);
    if (seeing.empty()) continue;
    Episode e;
    e.path = {b.nav.viewpoints[0].id};
    e.obj_id = obj.id;
    const int v = seeing.front();
    const std::vector<int> t = shortest_path(b.nav, 0, {v});
    ASSERT_FALSE(t.empty());
    const Outcome o = score_episode(ctx, e, {"g_0", t, true, obj.id});
    EXPECT_TRUE(o.success) << obj.id;
    EXPECT_TRUE(o.grounded) << obj.id;
    EXPECT_EQ(o.goal, b.region_code(obj.region));
    EXPECT_LE(o.shortest_to_goal, o.path_length + 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "metrics" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const fs::path& f, const std::string& text) { std::ofstream(f, std::ios::binary) << text; }

void expect_same(const Outcome& a, const Outcome& b) {
  EXPECT_EQ(a.instr_id, b.instr_id);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.oracle_success, b.oracle_success);
  EXPECT_EQ(a.stopped, b.stopped);
  EXPECT_EQ(a.stop_viewpoint, b.stop_viewpoint);
  EXPECT_EQ(a.stop_region, b.stop_region);
  EXPECT_EQ(a.stop_type, b.stop_type);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.goal_object, b.goal_object);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.path_length, b.path_length);
  EXPECT_EQ(a.shortest_to_stop_region, b.shortest_to_stop_region);
  EXPECT_EQ(a.shortest_to_goal, b.shortest_to_goal);
  EXPECT_EQ(a.nav_error, b.nav_error);
  EXPECT_EQ(a.grounded, b.grounded);
  EXPECT_EQ(a.tags, b.tags);
}

}  // namespace

TEST(ResultsIo, OutcomesAndMetricsRoundTrip) {
  const fs::path dir = scratch("round_trip");
  Episode unknown_goal = kitchen_episode();
  unknown_goal.goal_region_label = 'y';  // no balcony here: nav error is unreachable
  std::vector<Outcome> os = {
      score(rooms(), kitchen_episode(), {0, 1, 4, 5}, true),
      score(rooms(), kitchen_episode(), {0, 1, 2, 3, 6}, true),
      score(rooms(), unknown_goal, {0, 1}, false),
      score(objects(), bed_episode(), {0, 1, 2, 3}, true, 8),
  };
  for (size_t i = 0; i < os.size(); ++i) os[i].instr_id = std::to_string(i) + "_0";
  os[0].path_length = 0.1 + 0.2;  // not a short decimal: must survive exactly
  ASSERT_TRUE(std::isinf(os[2].nav_error));
  save_outcomes(os, dir / "outcomes.json");
  const std::vector<Outcome> back = load_outcomes(dir / "outcomes.json");
  ASSERT_EQ(back.size(), os.size());
  for (size_t i = 0; i < os.size(); ++i) expect_same(os[i], back[i]);
  const std::string bytes = slurp(dir / "outcomes.json");
  save_outcomes(back, dir / "outcomes.json");
  EXPECT_EQ(slurp(dir / "outcomes.json"), bytes);

  const Metrics m = aggregate({os[0], os[1], os[3]});
  const std::map<std::string, std::string> slots = {{"G", "type_markov"}, {"P", "noisy_oracle"}, {"M", "rule"}};
  save_metrics(m, slots, dir / "metrics.json");
  const MetricsFile mf = load_metrics(dir / "metrics.json");
  EXPECT_EQ(mf.slots, slots);
  EXPECT_EQ(mf.metrics.episodes, m.episodes);
  EXPECT_EQ(mf.metrics.sr, m.sr);
  EXPECT_EQ(mf.metrics.osr, m.osr);
  EXPECT_EQ(mf.metrics.spl, m.spl);
  EXPECT_EQ(mf.metrics.spl_nearest, m.spl_nearest);
  EXPECT_EQ(mf.metrics.rgs, m.rgs);
  EXPECT_EQ(mf.metrics.rgspl, m.rgspl);
  EXPECT_EQ(mf.metrics.nav_error, m.nav_error);
  EXPECT_EQ(mf.metrics.wrong_room_rate, m.wrong_room_rate);
  EXPECT_EQ(mf.metrics.wrong_room_stop_rate, m.wrong_room_stop_rate);
  EXPECT_EQ(mf.metrics.stop_confusion, m.stop_confusion);
  EXPECT_EQ(mf.metrics.tags, m.tags);
  const std::string text = slurp(dir / "metrics.json");
  for (const char* key : {"\"sr\"", "\"osr\"", "\"spl\"", "\"spl_nearest\"", "\"rgs\"", "\"rgspl\"", "\"nav_error\"",
                          "\"wrong_room_rate\"", "\"wrong_room_stop_rate\"", "\"episodes\"", "\"stop_confusion\"",
                          "\"tags\"", "\"slots\"", "\"-\": 1"})
    EXPECT_NE(text.find(key), std::string::npos) << key;
}

TEST(ResultsIo, ResultsRoundTrip) {
  const fs::path dir = scratch("results");
  const std::vector<ResultEntry> rs = {
      {"1_0", {{"v0", 0.1 + 0.2, 0.0}, {"v1", -1.5707963267948966, 0.25}}, std::nullopt},
      {"o1_0", {{"v0", 0.0, 0.0}}, 7, true},
      {"o2_0", {{"v0", 0.0, 0.0}}, std::nullopt, true},  // an object goal that grounded nothing
  };
  save_results(rs, dir / "results.json");
  const std::vector<ResultEntry> back = load_results(dir / "results.json");
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < rs.size(); ++i) {
    EXPECT_EQ(back[i].instr_id, rs[i].instr_id);
    EXPECT_EQ(back[i].pred_obj_id, rs[i].pred_obj_id);
    EXPECT_EQ(back[i].object_goal, rs[i].object_goal);
    ASSERT_EQ(back[i].trajectory.size(), rs[i].trajectory.size());
    for (size_t k = 0; k < rs[i].trajectory.size(); ++k) {
      EXPECT_EQ(back[i].trajectory[k].viewpoint, rs[i].trajectory[k].viewpoint);
      EXPECT_EQ(back[i].trajectory[k].heading, rs[i].trajectory[k].heading);
      EXPECT_EQ(back[i].trajectory[k].elevation, rs[i].trajectory[k].elevation);
    }
  }
  const std::string text = slurp(dir / "results.json");
  // only the object-goal entries, the second as null
  EXPECT_EQ(std::count_if(text.begin(), text.end(), [&, i = size_t{0}](char) mutable { return text.compare(i++, 9, "predObjId") == 0; }), 2);
  EXPECT_NE(text.find("\"predObjId\": null"), std::string::npos) << text;
}

TEST(ResultsIo, BadFilesNameTheFileAndTheProblem) {
  const fs::path dir = scratch("bad");
  auto message = [](const fs::path& f) {
    try {
      load_outcomes(f);
    } catch (const sim::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir / "missing.json").find("missing.json: cannot open"), std::string::npos);
  spit(dir / "broken.json", "[{");
  EXPECT_NE(message(dir / "broken.json").find("malformed JSON"), std::string::npos);
  spit(dir / "object.json", "{}");
  EXPECT_NE(message(dir / "object.json").find("not a JSON array"), std::string::npos);
  spit(dir / "no_success.json", R"([{"instr_id": "1_0"}])");
  EXPECT_NE(message(dir / "no_success.json").find("entry 0: missing \"success\""), std::string::npos);
  // fields that contradict each other (scoring derives them all from one trajectory): a hand edit
  // merged into an SR above the OSR
  const std::string base = R"("instr_id": "1_0", "stop_viewpoint": "v1", "stop_region": 1, "stop_type": "k", "goal": "k",
      "steps": 2, "path_length": 3.5)";
  const std::vector<std::pair<std::string, std::string>> contradictions = {
      {R"("success": true, "stopped": true, "oracle_success": false, "tags": [])", "\"success\" is true but \"oracle_success\" is false"},
      {R"("success": false, "stopped": true, "grounded": true, "tags": [])", "\"grounded\" is true but \"success\" is false"},
      {R"("success": true, "stopped": true, "tags": ["timeout"])", "\"stopped\" is true but it is tagged \"timeout\""},
      {R"("success": false, "stopped": false, "tags": [])", "\"stopped\" is false but it is not tagged \"timeout\""},
      {R"("success": false, "stopped": false, "tags": ["timeout", "wrong_room_stop"])", "tagged \"wrong_room_stop\" but it did not stop"},
  };
  for (const auto& [fields, problem] : contradictions) {
    spit(dir / "contradicts.json", "[{" + base + ", " + fields + "}]");
    EXPECT_NE(message(dir / "contradicts.json").find("contradicts.json: entry 0: " + problem), std::string::npos) << fields;
  }
  spit(dir / "consistent.json", "[{" + base + R"(, "success": true, "stopped": true, "oracle_success": true, "grounded": true, "tags": []}])");
  EXPECT_EQ(message(dir / "consistent.json"), "no error");
  // an object goal reached from across a doorway: a success that stopped in a room of another type
  spit(dir / "doorway.json", "[{" + base + R"(, "success": true, "stopped": true, "oracle_success": true, "goal_object": 7, "tags": ["wrong_room_stop"]}])");
  EXPECT_EQ(message(dir / "doorway.json"), "no error");
  spit(dir / "results.json", R"([{"instr_id": "1_0", "trajectory": [["v0", 0]]}])");
  EXPECT_THROW(load_results(dir / "results.json"), sim::Error);
  spit(dir / "metrics.json", R"({"sr": 1})");
  EXPECT_THROW(load_metrics(dir / "metrics.json"), sim::Error);
}

namespace {

std::string outcome_json(const std::string& id, bool success, const std::string& tags) {
  std::ostringstream s;
  s << R"({"instr_id": ")" << id << R"(", "success": )" << (success ? "true" : "false")
    << R"(, "stopped": )" << (tags.find("timeout") == std::string::npos ? "true" : "false")  // as scoring tags it
    << R"(, "stop_viewpoint": "v1", "stop_region": 0, "stop_type": "h", "goal": "k",)"
    << R"( "steps": 1, "path_length": 2.0, "tags": [)" << tags << "]}";
  return s.str();
}

struct CliResult {
  int code;
  std::string out, err;
};

CliResult run_toponav(const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string(TOPONAV_BINARY) + " " + args + " >" + (dir / "stdout").string() + " 2>" +
                          (dir / "stderr").string();
  const int status = std::system(cmd.c_str());
  return {WEXITSTATUS(status), slurp(dir / "stdout"), slurp(dir / "stderr")};
}

}  // namespace

TEST(Diff, ListsFlipsAndTagChanges) {
  const fs::path dir = scratch("diff");
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  spit(dir / "a" / "outcomes.json",
       "[" + outcome_json("1_0", false, R"("timeout")") + "," + outcome_json("2_0", true, "") + "," +
           outcome_json("3_0", false, R"("wrong_room_stop")") + "," +
           outcome_json("4_0", false, R"("wrong_room_stop", "loop")") + "]");
  spit(dir / "b" / "outcomes.json",
       "[" + outcome_json("1_0", true, "") + "," + outcome_json("2_0", true, "") + "," +
           outcome_json("3_0", false, R"("wrong_room_stop")") + "," +
           outcome_json("4_0", false, R"("wrong_room_stop")") + "," + outcome_json("5_0", true, "") + "]");
  const CliResult r = run_toponav("diff " + (dir / "a").string() + " " + (dir / "b").string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("flip    1_0  A: fail [timeout]  B: success []\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tags    4_0  A: fail [wrong_room_stop loop]  B: fail [wrong_room_stop]\n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("only-b  5_0  success []\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("2_0"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("3_0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 outcome flips (1 to success, 0 to failure), 1 tag changes; 4 episodes in both, "
                       "0 only in A, 1 only in B\n"),
            std::string::npos)
      << r.out;
}

TEST(Diff, RunsOfDifferentEpisodesFilesArePairedOnlyWhenAsked) {
  // b ran a subset of a's episodes file (another file, so another digest): its entries are a's
  const fs::path dir = scratch("diff_other_episodes");
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  spit(dir / "a" / "outcomes.json", "[" + outcome_json("1_0", false, R"("timeout")") + "," + outcome_json("2_0", true, "") + "]");
  spit(dir / "b" / "outcomes.json", "[" + outcome_json("1_0", true, "") + "]");
  toponav::engine::EvalRun run;
  run.complete = true, run.entries = 2, run.first = 0, run.end = 2, run.max_steps = 15, run.top_k = 3;
  run.episodes_digest = "00000000000000aa";
  run.slots = {{"agent", "G,P,M"}};
  toponav::engine::save_eval_run(run, dir / "a" / "run.json");
  run.entries = 1, run.end = 1, run.episodes_digest = "00000000000000bb";
  toponav::engine::save_eval_run(run, dir / "b" / "run.json");
  const std::string both = (dir / "a").string() + " " + (dir / "b").string();
  CliResult r = run_toponav("diff " + both, dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("their entries of one instr_id are different episodes (diff --other-episodes pairs them all the same)"),
            std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = run_toponav("diff --other-episodes " + both, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("flip    1_0  A: fail [timeout]  B: success []\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 episodes in both, 1 only in A, 0 only in B"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("are runs of different episodes files; entries are paired by instr_id"), std::string::npos) << r.err;
  // the same file on both sides: nothing to say
  fs::copy_file(dir / "a" / "run.json", dir / "b" / "run.json", fs::copy_options::overwrite_existing);
  r = run_toponav("diff --other-episodes " + both, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST(Diff, MissingOrBadFileIsOneLineAndNonZero) {
  const fs::path dir = scratch("diff_bad");
  fs::create_directories(dir / "a");
  spit(dir / "a" / "outcomes.json", "[" + outcome_json("1_0", true, "") + "]");
  CliResult r = run_toponav("diff " + (dir / "a").string() + " " + (dir / "nowhere").string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find((dir / "nowhere" / "outcomes.json").string()), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  fs::create_directories(dir / "b");
  spit(dir / "b" / "outcomes.json", R"([{"instr_id": "1_0", "success": "yes"}])");
  r = run_toponav("diff " + (dir / "a").string() + " " + (dir / "b").string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("\"success\" is not a boolean"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}
