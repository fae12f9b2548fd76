// The learned perception slot: networks with small fresh weights (the fixture catalogue furnishes
// the buildings, so no shipped accuracy is asserted here), run end to end through the agent;
// the views towards candidates; pair sampling; weight-file errors through the CLI.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <atomic>
#include <thread>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "engine/agent.h"
#include "engine/geodesic.h"
#include "engine/learned_perception.h"
#include "engine/same_room_data.h"
#include "engine/trace.h"
#include "engine/view_features.h"
#include "models/weights_io.h"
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

std::shared_ptr<const models::ViewNet> tiny_view_net(const models::RoomClassifier& cnn, models::Rng& rng) {
  models::ViewNetConfig vc;
  vc.input_dim = view_row_dim(cnn.feature_dim());
  vc.hidden = {8};
  vc.classes = cnn.classes();
  return std::make_shared<const models::ViewNet>(vc, rng);
}

std::shared_ptr<const LearnedPerception> tiny_perception(size_t memo_bytes = LearnedPerception::kDefaultMemoBytes) {
  auto cnn = std::make_shared<const models::RoomClassifier>(tiny_cnn_config(), 7);
  models::SameRoomConfig sc;
  sc.feature_dim = cnn->feature_dim();
  sc.hidden = {16, 8, 4};
  sc.appearance_dim = kAppearanceDim;  // the shipped kind: features, pose and colours
  models::Rng rng(3);
  auto mlp = std::make_shared<const models::SameRoomNet>(sc, rng);
  return std::make_shared<const LearnedPerception>(cnn, mlp, tiny_view_net(*cnn, rng), "learned (test nets)", memo_bytes);
}

/// The observation at viewpoint 0 of `b`, with its world-aligned panorama and no render.
sim::Observation first_observation(const std::shared_ptr<const sim::Building>& b) {
  sim::SimulatorConfig sc;
  sc.render = false;
  sc.world_panorama = true;
  sim::Simulator w(b, sc);
  return w.reset({b->nav.viewpoints[0].id, 0.0});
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

TEST(ViewEvidence, HandComputedProductAndFusion) {
  ViewEvidence v;
  EXPECT_TRUE(v.distribution().empty());
  const ClassDistribution pano = {0.2, 0.8};
  EXPECT_EQ(fuse_view_evidence(pano, v, 0.5), pano) << "no view seen: the panorama alone";
  v.add({0.8, 0.2});
  v.add({0.6, 0.4});
  EXPECT_EQ(v.views, 2);
  // Π v = (0.48, 0.08) → (6/7, 1/7)
  ASSERT_EQ(v.distribution().size(), 2u);
  EXPECT_NEAR(v.distribution()[0], 6.0 / 7.0, 1e-12);
  EXPECT_NEAR(v.distribution()[1], 1.0 / 7.0, 1e-12);
  // β = 0.5: (0.2 √0.48, 0.8 √0.08) renormalised
  const double a = 0.2 * std::sqrt(0.48), c = 0.8 * std::sqrt(0.08);
  const ClassDistribution f = fuse_view_evidence(pano, v, 0.5);
  EXPECT_NEAR(f[0], a / (a + c), 1e-12);
  EXPECT_NEAR(f[1], c / (a + c), 1e-12);
  EXPECT_EQ(fuse_view_evidence(pano, v, 0.0), pano) << "β = 0: the panorama alone";
  // a zero in a view is clipped at 1e-6, not log(0)
  ViewEvidence z;
  z.add({1.0, 0.0});
  const ClassDistribution g = fuse_view_evidence({0.5, 0.5}, z, 1.0);
  EXPECT_NEAR(g[1], 1e-6 / (1.0 + 1e-6), 1e-12);
  EXPECT_TRUE(std::isfinite(g[0]));
}

TEST(LearnedPerception, ANewCameraIsThePanoramaTimesTheViewsTowardsItSeenBefore) {
  const auto b = generated();
  const auto p = tiny_perception();
  const AgentSpec spec = AgentSpec::parse("G,P,M");
  const AgentModules m = AgentModules::resolve(spec, make_type_markov_predictor(TypeMarkovTable{}), p);
  const sim::Simulator w(b, agent_simulator_config(spec, m));
  for (const double beta : {0.0, 0.25}) {
    AgentConfig cfg;
    cfg.spec = spec;
    cfg.max_steps = 8;
    cfg.view_evidence = beta;
    Agent a(w, GroundTruth::of(w), episode_to(*b, 'k'), 0, cfg, m);
    std::vector<StepRecord> steps;
    while (!a.done()) steps.push_back(a.step());
    int fused = 0;
    for (size_t i = 0; i < steps.size(); ++i) {
      const StepRecord& r = steps[i];
      // the views towards this viewpoint in the steps before, one per place seen from
      ViewEvidence want;
      std::set<int> from;
      for (size_t j = 0; j < i; ++j)
        for (const CandidateRecord& c : steps[j].candidates)
          if (c.index == r.viewpoint_index && from.insert(steps[j].viewpoint_index).second) want.add(c.view);
      if (!r.new_camera) {
        EXPECT_TRUE(r.view_evidence.empty()) << "a revisit makes no camera";
        continue;
      }
      sim::Simulator probe(w);
      const ClassDistribution pano = p->perceive(probe.reset({r.viewpoint, 0.0})).probs;
      const ClassDistribution expect = fuse_view_evidence(pano, want, beta);
      ASSERT_EQ(r.perception.size(), expect.size());
      for (size_t k = 0; k < expect.size(); ++k) EXPECT_NEAR(r.perception[k], expect[k], 1e-9) << "step " << i << " class " << k;
      if (want.views == 0) {
        EXPECT_TRUE(r.view_evidence.empty());
        continue;
      }
      ++fused;
      const ClassDistribution said = want.distribution();
      ASSERT_EQ(r.view_evidence.size(), said.size());
      for (size_t k = 0; k < said.size(); ++k) EXPECT_NEAR(r.view_evidence[k], said[k], 1e-9);
      if (beta == 0.0) EXPECT_EQ(r.perception, pano) << "β = 0: the classifier's panorama alone";
      else EXPECT_NE(r.perception, pano);
    }
    EXPECT_GT(fused, 0) << "the agent walked to a viewpoint it had seen a view of (β " << beta << ")";
  }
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

TEST(ViewFeatures, ColumnsLookWhereThePanoramaDoes) {
  // 8 columns of a heading-0 panorama: column 4 starts at heading 0 (the centre), column 0 at −π
  EXPECT_NEAR(column_heading(3.5, 8), 0.0, 1e-12);
  EXPECT_NEAR(column_heading(-0.5, 8), -M_PI, 1e-12);
  EXPECT_NEAR(column_heading(5.5, 8), M_PI / 2, 1e-12);
}

TEST(ViewFeatures, NarrowPoolsReadTheColumnsTowardsTheCandidate) {
  FeatureMap m;
  m.channels = 2;
  m.rows = 2;
  m.cols = 8;
  m.data.assign(2 * 2 * 8, 0.0f);
  auto set = [&](int c, int y, int x, float v) { m.data[(static_cast<size_t>(c) * 2 + y) * 8 + x] = v; };
  set(0, 0, 6, 1.0f);  // channel 0, upper row, column 6 (heading 5π/8)
  set(1, 1, 0, 1.0f);  // channel 1, lower row, column 0 (heading −7π/8, just past the seam)
  const std::vector<float> towards6 = view_row(m, column_heading(6, 8), 0.1, 2.0);
  ASSERT_EQ(towards6.size(), static_cast<size_t>(view_row_dim(2)));
  const std::vector<float> away = view_row(m, column_heading(2, 8), 0.1, 2.0);
  EXPECT_GT(towards6[0], 0.8f);            // narrow, upper rows, channel 0: mostly column 6
  EXPECT_LT(away[0], 1e-3f);
  EXPECT_FLOAT_EQ(towards6[2 + 0], 0.0f);  // narrow, lower rows, channel 0: nothing there
  EXPECT_GT(towards6[4], away[4]);         // the wide pool leans the same way, less sharply
  EXPECT_GT(towards6[4], 0.0f);
  EXPECT_FLOAT_EQ(towards6[6], away[6]);   // the whole-map mean does not depend on the heading
  EXPECT_FLOAT_EQ(towards6[6], 0.5f / 8);
  EXPECT_FLOAT_EQ(towards6[8], 2.0f / static_cast<float>(kViewDistanceScale));
  EXPECT_FLOAT_EQ(towards6[9], 0.1f);
  // round the seam: heading +π sees column 0 as well as column 7
  const std::vector<float> back = view_row(m, M_PI, 0.0, 1.0);
  EXPECT_GT(back[2 + 1], 0.3f);
  // a map without data, or a NaN heading, is refused
  FeatureMap empty;
  EXPECT_THROW(view_row(empty, 0.0, 0.0, 1.0), models::Error);
  EXPECT_THROW(view_row(m, std::nan(""), 0.0, 1.0), models::Error);
}

TEST(LearnedPerception, ABoundedMemoGivesTheSameOutputsOnAnyNumberOfThreads) {
  // a memo of 1 byte is emptied before every viewpoint: every output is made again, from two
  // threads at once, and must equal the unbounded memo's
  const auto b = generated();
  const auto full = tiny_perception(), tiny = tiny_perception(1);
  sim::SimulatorConfig sc;
  sc.render = false;
  sc.world_panorama = true;
  const sim::Simulator w(b, sc);
  std::vector<sim::Observation> obs;
  for (int v = 0; v < std::min(6, b->nav.size()); ++v) obs.push_back(sim::Simulator(w).reset({b->nav.viewpoints[v].id, 0.0}));
  std::atomic<int> mismatches{0};
  auto check = [&](int offset) {
    for (int round = 0; round < 3; ++round)
      for (size_t i = 0; i < obs.size(); ++i) {
        const sim::Observation& o = obs[(i + offset) % obs.size()];
        if (tiny->perceive(o).probs != full->perceive(o).probs) ++mismatches;
        for (const sim::Candidate& c : o.candidates)
          if (tiny->view(o, c) != full->view(o, c)) ++mismatches;
      }
  };
  std::thread other(check, 3);
  check(0);
  other.join();
  EXPECT_EQ(mismatches, 0);
  EXPECT_THROW(tiny->view(obs[0], sim::Candidate{}), sim::Error);  // not one of its candidates
}

TEST(LearnedPerception, ViewsAreTheViewModelOnTheCameraMap) {
  const auto b = generated();
  const auto p = tiny_perception();
  const sim::Observation o = first_observation(b);
  ASSERT_FALSE(o.candidates.empty());
  // the same numbers by hand: classifier map of the panorama -> view row -> view model
  auto cnn = std::make_shared<const models::RoomClassifier>(tiny_cnn_config(), 7);
  models::Rng rng(3);
  models::SameRoomConfig src;
  src.feature_dim = cnn->feature_dim();
  src.hidden = {16, 8, 4};
  src.appearance_dim = kAppearanceDim;
  const models::SameRoomNet unused(src, rng);  // drawn first, as tiny_perception does
  const auto views = tiny_view_net(*cnn, rng);
  const RoomClassification rc = classify_panorama(*cnn, o.world_panorama->get());
  const std::vector<ClassDistribution> expect = classify_views(*views, rc.map, o.candidates);
  for (size_t i = 0; i < o.candidates.size(); ++i) {
    const ClassDistribution v = p->view(o, o.candidates[i]);
    ASSERT_EQ(v.size(), expect[i].size());
    for (size_t k = 0; k < v.size(); ++k) EXPECT_NEAR(v[k], expect[i][k], 1e-6);
  }
  // different candidates see different directions, so their views differ
  if (o.candidates.size() > 1) {
    EXPECT_NE(p->view(o, o.candidates[0]), p->view(o, o.candidates[1]));
  }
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
  EXPECT_THROW(load_learned_perception(res / "models" / kRoomClassifierFile, bad, res / "models" / kViewModelFile), models::Error);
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

TEST(LearnedPerception, ViewModelOfAnotherClassifierIsRefusedInOneLine) {
  const fs::path res = scratch("learned_perception_views");
  const models::RoomClassifier cnn(tiny_cnn_config(), 1), other(tiny_cnn_config(), 2);
  cnn.save(res / "rc.tnw");
  other.save(res / "other.tnw");
  models::Rng rng(4);
  models::SameRoomConfig sc;
  sc.feature_dim = cnn.feature_dim();
  sc.hidden = {4};
  models::SameRoomNet(sc, rng).save(res / "sr.tnw");
  models::ViewNet v = *tiny_view_net(cnn, rng);
  v.set_feature_source(models::weights_checksum(res / "other.tnw"));
  v.save(res / "view.tnw");
  try {
    load_learned_perception(res / "rc.tnw", res / "sr.tnw", res / "view.tnw");
    FAIL() << "loaded a view model of another classifier";
  } catch (const models::Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos);
    EXPECT_NE(m.find((res / "view.tnw").string()), std::string::npos) << m;
    EXPECT_NE(m.find("another room classifier"), std::string::npos) << m;
  }
  v.set_feature_source(models::weights_checksum(res / "rc.tnw"));
  v.save(res / "view.tnw");
  EXPECT_NO_THROW(load_learned_perception(res / "rc.tnw", res / "sr.tnw", res / "view.tnw"));
}

TEST(LearnedPerception, AFineViewModelReadsTheFinerMapAndAWrongWidthIsRefused) {
  const auto b = generated();
  const sim::Observation o = first_observation(b);
  ASSERT_FALSE(o.candidates.empty());
  auto cnn = std::make_shared<const models::RoomClassifier>(tiny_cnn_config(), 7);
  models::Rng rng(3);
  models::SameRoomConfig src;
  src.feature_dim = cnn->feature_dim();
  src.hidden = {16, 8, 4};
  auto mlp = std::make_shared<const models::SameRoomNet>(src, rng);
  models::ViewNetConfig vc;
  vc.input_dim = view_row_dim(cnn->feature_dim(), cnn->config().fine_dim());
  vc.hidden = {8};
  vc.classes = cnn->classes();
  auto fine_net = std::make_shared<const models::ViewNet>(vc, rng);
  const LearnedPerception p(cnn, mlp, fine_net, "learned (fine views)");
  const RoomClassification rc = classify_panorama(*cnn, o.world_panorama->get());
  ASSERT_EQ(rc.fine_map.cols, 2 * rc.map.cols);
  const std::vector<ClassDistribution> expect = classify_views(*fine_net, rc.map, o.candidates, &rc.fine_map);
  for (size_t i = 0; i < o.candidates.size(); ++i) EXPECT_EQ(p.view(o, o.candidates[i]), expect[i]);
  EXPECT_THROW(classify_views(*fine_net, rc.map, o.candidates), models::Error);  // no fine map given
  vc.input_dim += 1;
  auto odd = std::make_shared<const models::ViewNet>(vc, rng);
  try {
    LearnedPerception bad(cnn, mlp, odd, "learned (odd views)");
    FAIL() << "a view model of another width was accepted";
  } catch (const models::Error& e) {
    EXPECT_NE(std::string(e.what()).find("reads rows of"), std::string::npos) << e.what();
  }
}
