// The learned perception slot: networks with small fresh weights (the fixture catalogue furnishes
// the buildings, so no shipped accuracy is asserted here), run end to end through the agent;
// the view sector; pair sampling; weight-file errors through the CLI.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "engine/agent.h"
#include "engine/geodesic.h"
#include "engine/learned_perception.h"
#include "engine/same_room_data.h"
#include "engine/trace.h"
#include "models/error.h"
#include "sim/error.h"
#include "sim/procgen/generator.h"
#include "sim/region_codes.h"
#include "tests/engine/toy_building.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav;
using namespace toponav::engine;
namespace fs = std::filesystem;

namespace {

std::shared_ptr<const sim::Building> generated() {
  static auto b = std::make_shared<const sim::Building>(sim::generate_building("test", 21, 2, toponav::test::fixture_furniture()));
  return b;
}

models::RoomClassifierConfig tiny_cnn_config() {
  models::RoomClassifierConfig c;
  c.width = 64;
  c.height = 32;
  c.channels = {8, 16};
  return c;
}

std::shared_ptr<const LearnedPerception> tiny_perception() {
  auto cnn = std::make_shared<const models::RoomClassifier>(tiny_cnn_config(), 7);
  models::SameRoomConfig sc;
  sc.feature_dim = cnn->feature_dim();
  sc.hidden = {16, 8, 4};
  models::Rng rng(3);
  auto mlp = std::make_shared<const models::SameRoomNet>(sc, rng);
  return std::make_shared<const LearnedPerception>(cnn, mlp, "learned (test nets)");
}

Episode episode_to(const sim::Building& b, char goal) {
  int start = 0;
  while (b.nav.viewpoints[start].region_code == goal) ++start;
  Episode e;
  e.scan = b.id;
  e.path_id = "lp";
  e.instructions = {"go"};
  e.goal_region_label = goal;
  for (int v : shortest_path(b.nav, start, viewpoints_of_type(b.nav, goal))) e.path.push_back(b.nav.viewpoints[v].id);
  return e;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(TOPONAV_TEST_OUTPUT) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(LearnedPerception, RunsAnAgentEpisodeEndToEndAndNamesItself) {
  const auto b = generated();
  const auto p = tiny_perception();
  const AgentSpec spec = AgentSpec::parse("G,P,M");
  const AgentModules m = AgentModules::resolve(spec, make_type_markov_predictor(TypeMarkovTable{}), p);
  AgentConfig cfg;
  cfg.spec = spec;
  cfg.max_steps = 6;
  const sim::Simulator w(b, agent_simulator_config(spec, m));
  EXPECT_TRUE(w.config().world_panorama);
  Agent a(w, GroundTruth::of(w), episode_to(*b, 'k'), 0, cfg, m);
  Trace t;
  t.slots = m.slot_names(spec);
  while (!a.done()) t.steps.push_back(a.step());
  ASSERT_FALSE(t.steps.empty());
  for (const StepRecord& r : t.steps) {
    double sum = 0.0;
    for (double x : r.perception) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-5);
    for (const auto& s : r.same_room) EXPECT_TRUE(s.second >= 0.0 && s.second <= 1.0);
    for (const CandidateRecord& c : r.candidates) EXPECT_EQ(c.view.size(), static_cast<size_t>(sim::kNumRegionCodes));
  }
  // the graph follows the mapping rule: a camera shares a room only with a camera it scored > 0.5
  const SceneGraph& g = t.steps.back().graph;
  EXPECT_GE(g.rooms.size(), 1u);
  const std::string json = trace_json(t);
  EXPECT_NE(json.find("learned (test nets)"), std::string::npos);
  EXPECT_EQ(t.slots.at("perception"), "learned (test nets)");
  EXPECT_EQ(t.slots.at("localisation"), "learned (test nets)");
  // same viewpoint → same output (memoised or not)
  sim::Simulator probe(w);
  const sim::Observation o = probe.reset({b->nav.viewpoints[0].id, 1.0});
  ASSERT_TRUE(o.world_panorama);
  EXPECT_EQ(p->perceive(o).probs, tiny_perception()->perceive(o).probs);
  EXPECT_EQ(p->perceive(o).feature, tiny_perception()->perceive(o).feature);
  // the world-aligned panorama does not depend on the agent's heading
  const sim::Observation turned = probe.reset({b->nav.viewpoints[0].id, 2.5});
  EXPECT_EQ(turned.world_panorama->get().rgb, o.world_panorama->get().rgb);
  // colour and depth only: the label channels are ground truth
  EXPECT_FALSE(o.world_panorama->get().depth.empty());
  EXPECT_TRUE(o.world_panorama->get().region.empty());
  EXPECT_TRUE(o.world_panorama->get().object.empty());
}

TEST(LearnedPerception, GraphOnlyBuildingIsAOneLineError) {
  const auto b = test::toy_building({{0, 0, 0, 'h'}, {2, 0, 1, 'k'}}, {{0, 1}});
  const AgentSpec spec = AgentSpec::parse("G,P,M");
  AgentConfig cfg;
  cfg.spec = spec;
  Episode e = episode_to(*b, 'k');
  try {
    const AgentModules m = AgentModules::resolve(spec, make_type_markov_predictor(TypeMarkovTable{}), tiny_perception());
    const sim::Simulator w(b, agent_simulator_config(spec, m));
    Agent a(w, GroundTruth::of(w), e, 0, cfg, m);
    FAIL() << "ran on a graph-only building";
  } catch (const sim::Error& ex) {
    EXPECT_EQ(std::string(ex.what()).find('\n'), std::string::npos);
    EXPECT_NE(std::string(ex.what()).find("graph-only"), std::string::npos) << ex.what();
  }
}

TEST(LearnedPerception, SectorIsTheColumnsAroundTheCandidateRepeated) {
  sim::RenderOutput pano;
  pano.width = 64;
  pano.height = 2;
  pano.rgb.resize(64 * 2 * 3);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 64; ++x) pano.rgb[(y * 64 + x) * 3] = static_cast<uint8_t>(x);
  // heading 0 is the centre column (32); ±45° = ±8 columns; heading π/2 (right) is column 48
  const sim::RenderOutput s0 = panorama_sector(pano, 0.0);
  EXPECT_EQ(s0.rgb[0], 24);
  EXPECT_EQ(s0.rgb[15 * 3], 39);
  EXPECT_EQ(s0.rgb[16 * 3], 24);  // repeated round
  const sim::RenderOutput s90 = panorama_sector(pano, M_PI / 2);
  EXPECT_EQ(s90.rgb[8 * 3], 48);
  const sim::RenderOutput sback = panorama_sector(pano, M_PI);  // wraps across the seam
  EXPECT_EQ(sback.rgb[0], 56);
  EXPECT_EQ(sback.rgb[8 * 3], 0);
}

TEST(SameRoomData, PairsAreBalancedNearAndOnOneFloor) {
  const auto& b = *generated();
  const std::vector<int> vps = labelled_viewpoints(b);
  PairSampling s;
  s.per_class = 50;
  const auto pairs = sample_pairs(b, vps, s, 1);
  ASSERT_FALSE(pairs.empty());
  int same = 0;
  for (const auto& p : pairs) {
    const int a = vps[static_cast<size_t>(p.a)], c = vps[static_cast<size_t>(p.b)];
    EXPECT_EQ(viewpoint_floor(b, a), viewpoint_floor(b, c));
    EXPECT_LE((b.nav.viewpoints[a].position - b.nav.viewpoints[c].position).norm(), kPairRange);
    const bool truly = b.nav.viewpoints[a].region_index == b.nav.viewpoints[c].region_index;
    EXPECT_EQ(truly, p.same > 0.5f);
    same += truly;
  }
  EXPECT_EQ(2 * same, static_cast<int>(pairs.size()));
  EXPECT_EQ(sample_pairs(b, vps, s, 1).size(), pairs.size());
}

TEST(LearnedPerception, CorruptWeightFileIsAOneLineErrorNamingTheFile) {
  const fs::path res = scratch("learned_perception_res");
  fs::create_directories(res / "models");
  const models::RoomClassifier cnn(tiny_cnn_config(), 1);
  cnn.save(res / "models" / kRoomClassifierFile);
  const fs::path bad = res / "models" / kSameRoomFile;
  std::ofstream(bad, std::ios::binary) << "TOPONAVW this is not a weight file at all, just text";
  EXPECT_THROW(load_learned_perception(res / "models" / kRoomClassifierFile, bad), models::Error);
  // through the CLI: the unstarred P loads the shipped weights first
  const fs::path err = res / "err.txt", out = res / "never";
  const std::string cmd = "TOPONAV_RESOURCES=" + res.string() + " " + std::string(TOPONAV_BINARY) +
                          " eval --buildings " + res.string() + " --episodes " + (res / "none.json").string() +
                          " --agent P,M --out " + out.string() + " 2>" + err.string();
  EXPECT_NE(std::system(cmd.c_str()), 0);
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_NE(text.find(bad.string()), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
}
