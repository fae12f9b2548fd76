// The observation boundary (engine/ground_truth.h): learned slots see observations, never the
// building's ground truth. The static_asserts make a leak a compile error; the runtime test
// checks what a learned slot and the predictor are actually handed during an episode.
#include <gtest/gtest.h>

#include <concepts>
#include <memory>
#include <type_traits>

#include "engine/agent.h"
#include "engine/geodesic.h"
#include "engine/ground_truth.h"
#include "engine/perception.h"
#include "engine/prediction.h"
#include "sim/error.h"
#include "sim/procgen/generator.h"
#include "sim/region_codes.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav;
using namespace toponav::engine;

namespace {

// --- compile time: no learned interface accepts the answer key -------------------------------
template <class T>
concept PerceiveAccepts = requires(const Perception& p, const T& x) { p.perceive(x); };
template <class T>
concept ViewAccepts = requires(const Perception& p, const T& x, const sim::Candidate& c) { p.view(x, c); };
template <class T>
concept PredictAccepts = requires(const Predictor& p, const T& x) { p.predict(x); };

static_assert(PerceiveAccepts<sim::Observation>);
static_assert(!PerceiveAccepts<GroundTruth> && !PerceiveAccepts<OracleQuery> && !PerceiveAccepts<sim::Building> &&
              !PerceiveAccepts<sim::NavGraph>);
static_assert(ViewAccepts<sim::Observation>);
static_assert(!ViewAccepts<GroundTruth> && !ViewAccepts<OracleQuery> && !ViewAccepts<sim::Building>);
static_assert(PredictAccepts<PredictionInput>);
static_assert(!PredictAccepts<GroundTruth> && !PredictAccepts<OracleQuery> && !PredictAccepts<sim::Building>);
// PredictionInput is the observed room graph: nothing of the building converts into it.
static_assert(!std::is_constructible_v<PredictionInput, const GroundTruth*>);
static_assert(!std::is_constructible_v<PredictionInput, const sim::Building*>);
// An oracle cannot sit in a learned slot of AgentModules (nor the other way round).
static_assert(!std::is_convertible_v<std::shared_ptr<const OraclePerception>, std::shared_ptr<const Perception>>);
static_assert(!std::is_convertible_v<std::shared_ptr<const Perception>, std::shared_ptr<const OraclePerception>>);
static_assert(!std::is_convertible_v<std::shared_ptr<const OraclePredictor>, std::shared_ptr<const Predictor>>);
// The navigator's input carries the agent's own map, not the building's graph.
template <class N>
concept HasBuildingGraph = requires(N n) { n.graph; };
static_assert(!HasBuildingGraph<NavigatorInput>);

// --- run time: what the slots are handed ----------------------------------------------------
/// A learned perception that records what it is given (uniform outputs).
class SpyPerception final : public Perception {
 public:
  mutable std::vector<sim::Observation> seen;
  mutable int views = 0, same_room_calls = 0;
  CameraPercept perceive(const sim::Observation& o) const override {
    seen.push_back(o);
    return {ClassDistribution(sim::kNumRegionCodes, 1.0 / sim::kNumRegionCodes), std::vector<float>(4, 0.5f)};
  }
  ClassDistribution view(const sim::Observation& o, const sim::Candidate& c) const override {
    ++views;
    EXPECT_TRUE(o.world_panorama);

    return ClassDistribution(sim::kNumRegionCodes, 1.0 / sim::kNumRegionCodes);
  }
  std::vector<double> same_room(const CameraMemory& here, const std::vector<CameraMemory>& earlier) const override {
    ++same_room_calls;
    EXPECT_EQ(here.feature->size(), 4u);
    for (const CameraMemory& m : earlier) EXPECT_EQ(m.feature->size(), 4u);
    return std::vector<double>(earlier.size(), 0.0);  // never the same room: a room per camera
  }
  std::string name() const override { return "spy"; }
  std::pair<int, int> panorama_size() const override { return {64, 32}; }
};

/// A predictor that records the observed room graph it is given.
class SpyPredictor final : public Predictor {
 public:
  mutable std::vector<std::pair<SceneGraph, int>> seen;
  Prediction predict(const PredictionInput& in) const override {
    seen.push_back({*in.graph, in.current_room});
    EXPECT_EQ(in.goal, 'k');
    return {};
  }
  std::string name() const override { return "spy predictor"; }
};

}  // namespace

TEST(ObservationBoundary, LearnedSlotsAreHandedObservationsAndTheObservedRoomGraph) {
  const auto b = std::make_shared<const sim::Building>(sim::generate_building("test", 21, 2, test::fixture_furniture()));
  int start = 0;
  while (b->nav.viewpoints[start].region_code == 'k' || b->nav.viewpoints[start].region_index < 0) ++start;
  Episode e;
  e.scan = b->id;
  e.path_id = "boundary";
  e.instructions = {"go to the kitchen"};
  e.goal_region_label = 'k';
  for (int v : shortest_path(b->nav, start, viewpoints_of_type(b->nav, 'k'))) e.path.push_back(b->nav.viewpoints[v].id);
  ASSERT_FALSE(e.path.empty());

  auto spy = std::make_shared<SpyPerception>();
  auto spy_g = std::make_shared<SpyPredictor>();
  AgentModules m;
  m.perception = spy;
  m.predictor = spy_g;
  AgentConfig cfg;
  cfg.spec = AgentSpec::parse("G,P,M");
  cfg.max_steps = 6;
  const sim::Simulator w(b, agent_simulator_config(cfg.spec, m));
  ASSERT_TRUE(w.config().world_panorama);
  Agent a(w, GroundTruth::of(w), e, 0, cfg, m);
  std::vector<StepRecord> recs;
  while (!a.done()) recs.push_back(a.step());

  // one perceive per new camera, each an observation of that step's viewpoint with its panorama
  int new_cameras = 0;
  for (const StepRecord& r : recs) new_cameras += r.new_camera;
  ASSERT_EQ(static_cast<int>(spy->seen.size()), new_cameras);
  EXPECT_EQ(spy->same_room_calls, new_cameras);
  EXPECT_GT(spy->views, 0);
  size_t k = 0;
  for (const StepRecord& r : recs) {
    if (!r.new_camera) continue;
    const sim::Observation& o = spy->seen[k++];
    EXPECT_EQ(o.viewpoint, r.viewpoint);
    EXPECT_EQ(o.building_id, b->id);
    ASSERT_TRUE(o.world_panorama);
    EXPECT_EQ(o.world_panorama->get().width, 64);  // the size the perception asked for
    EXPECT_EQ(o.world_panorama->get().height, 32);
    EXPECT_TRUE(o.world_panorama->get().region.empty());  // no label channels reach a learned slot
    EXPECT_TRUE(o.world_panorama->get().object.empty());
  }
  // the predictor saw the agent's scene graph of each step: its rooms, fused distributions, edges
  ASSERT_EQ(spy_g->seen.size(), recs.size());
  for (size_t i = 0; i < recs.size(); ++i) {
    const auto& [g, room] = spy_g->seen[i];
    EXPECT_EQ(room, recs[i].room);
    ASSERT_EQ(g.rooms.size(), recs[i].graph.rooms.size());
    for (size_t r = 0; r < g.rooms.size(); ++r) EXPECT_EQ(g.rooms[r].probs, recs[i].graph.rooms[r].probs);
    EXPECT_EQ(g.room_edges, recs[i].graph.room_edges);
  }
}

TEST(ObservationBoundary, AnAgentRefusesAGroundTruthOfAnotherBuilding) {
  const auto b1 = std::make_shared<const sim::Building>(sim::generate_building("test", 21, 2, test::fixture_furniture()));
  const auto b2 = std::make_shared<const sim::Building>(sim::generate_building("test", 21, 3, test::fixture_furniture()));
  sim::SimulatorConfig sc;
  sc.render = false;
  const sim::Simulator w1(b1, sc), w2(b2, sc);
  Episode e;
  e.scan = b1->id;
  e.path_id = "x";
  e.instructions = {"go to the kitchen"};
  e.goal_region_label = 'k';
  e.path.push_back(b1->nav.viewpoints[0].id);
  AgentConfig cfg;
  cfg.spec = AgentSpec::parse("G*,P*,M");
  EXPECT_THROW(Agent(w1, GroundTruth::of(w2), e, 0, cfg, AgentModules::resolve(cfg.spec, nullptr)), sim::Error);
}
