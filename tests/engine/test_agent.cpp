// The agent's loop and rule layers on toy graphs and generated buildings.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>

#include "sim/error.h"
#include "engine/agent.h"
#include "engine/geodesic.h"
#include "engine/metrics.h"
#include "sim/procgen/generator.h"
#include "tests/engine/toy_building.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav;
using namespace toponav::engine;

namespace {

Episode toy_episode(const sim::Building& b, int start, char goal, const std::string& id = "e0") {
  Episode e;
  e.scan = b.id;
  e.path_id = id;
  e.heading = 0.0;
  e.instructions = {"go to the goal"};
  e.goal_region_label = goal;
  for (int v : shortest_path(b.nav, start, viewpoints_of_type(b.nav, goal))) e.path.push_back(b.nav.viewpoints[v].id);
  return e;
}

sim::Simulator world(std::shared_ptr<const sim::Building> b) {
  sim::SimulatorConfig c;
  c.render = false;
  return sim::Simulator(std::move(b), c);
}

AgentConfig config(const std::string& spec, int max_steps = 15, uint64_t seed = 0) {
  AgentConfig c;
  c.spec = AgentSpec::parse(spec);
  c.max_steps = max_steps;
  c.seed = seed;
  return c;
}

// The behaviour tests run the unstarred perception slot with the noisy oracle in place of the
// learned one (the learned perception has its own tests in test_learned_perception.cpp).
AgentModules modules(const std::string& spec) {
  std::shared_ptr<const Predictor> markov = make_type_markov_predictor(TypeMarkovTable{});
  AgentSpec s = AgentSpec::parse(spec);
  if (!s.perception_oracle) s.perception_noisy = true;
  return AgentModules::resolve(s, markov);
}

Agent agent(const sim::Simulator& w, const Episode& e, size_t k, AgentConfig c, AgentModules m) {
  return Agent(w, GroundTruth::of(w), e, k, std::move(c), std::move(m));
}

std::vector<StepRecord> run(Agent& a) {
  std::vector<StepRecord> out;
  while (!a.done()) out.push_back(a.step());
  return out;
}

// A generated building with geometry (for the noisy perception, which stands for pixels).
std::shared_ptr<const sim::Building> generated() {
  static auto b = std::make_shared<const sim::Building>(sim::generate_building("test", 21, 2, toponav::test::fixture_furniture()));
  return b;
}

std::vector<Episode> generated_episodes(int n) {
  const auto& b = *generated();
  std::vector<Episode> out;
  const char goals[] = {'k', 'b', 'a', 'h', 'l', 'o', 'd', 'e'};
  for (int i = 0; static_cast<int>(out.size()) < n && i < 400; ++i) {
    const char goal = goals[i % 8];
    const int start = (i * 7) % b.nav.size();
    if (viewpoints_of_type(b.nav, goal).empty() || b.nav.viewpoints[start].region_code == goal) continue;
    out.push_back(toy_episode(b, start, goal, "g" + std::to_string(i)));
  }
  return out;
}

}  // namespace

TEST(AgentSpec, ParsesThePaperConfigurations) {
  for (const char* s : {"random", "baseline", "G", "G,P", "G,M", "G,P,M", "G*", "G,P*", "G,P*,M", "G*,P*,M", "G,P~,M"})
    EXPECT_EQ(AgentSpec::parse(s).str(), s);
  EXPECT_TRUE(AgentSpec::parse("G,P~").perception_noisy);
  EXPECT_FALSE(AgentSpec::parse("G,P~").needs_pixels());
  EXPECT_THROW(AgentSpec::parse("P,P~"), sim::Error);
  // an unstarred P without a learned implementation loaded is a one-line error, not a fallback
  EXPECT_THROW(AgentModules::resolve(AgentSpec::parse("G,P"), make_type_markov_predictor(TypeMarkovTable{})), sim::Error);
  EXPECT_TRUE(AgentSpec::parse("G,P*").perception_oracle);
  EXPECT_TRUE(AgentSpec::parse("G").needs_pixels());
  EXPECT_FALSE(AgentSpec::parse("G*,P*,M").needs_pixels());
  EXPECT_THROW(AgentSpec::parse("G,Q"), sim::Error);
  EXPECT_THROW(AgentSpec::parse("G,G"), sim::Error);
  EXPECT_THROW(AgentSpec::parse("M*"), sim::Error);
  EXPECT_THROW(AgentSpec::parse("G,P,M,"), sim::Error);  // a trailing comma, as a leading one
  EXPECT_THROW(AgentSpec::parse(",G"), sim::Error);
}

TEST(Agent, GraphOnlyBuildingRefusesASpecThatNeedsPixels) {
  const auto b = test::toy_building({{0, 0, 0, 'h'}, {2, 0, 1, 'k'}}, {{0, 1}});
  const Episode e = toy_episode(*b, 0, 'k');
  EXPECT_THROW(agent(world(b), e, 0, config("G,P"), modules("G,P")), sim::Error);
  EXPECT_NO_THROW(agent(world(b), e, 0, config("G*,P*,M"), modules("G*,P*,M")));
}

TEST(Agent, OracleAgentWalksToTheGoalAndStops) {
  // h0 - h1 - k2 - k3 ; a dead end b4 off h1
  const auto b = test::toy_building(
      {{0, 0, 0, 'h'}, {2, 0, 0, 'h'}, {4, 0, 1, 'k'}, {6, 0, 1, 'k'}, {2, 2, 2, 'b'}}, {{0, 1}, {1, 2}, {2, 3}, {1, 4}});
  const Episode e = toy_episode(*b, 0, 'k');
  Agent a = agent(world(b), e, 0, config("G*,P*,M"), modules("G*,P*,M"));
  const auto recs = run(a);
  ASSERT_TRUE(a.stopped());
  EXPECT_EQ(b->nav.viewpoints[a.trajectory().back()].region_code, 'k');
  // the record holds the teacher and the ground truth
  EXPECT_EQ(recs[0].teacher, "vp1");
  EXPECT_EQ(recs[0].truth.next_region, 1);
  EXPECT_NEAR(recs[0].truth.distance_to_goal, 4.0, 1e-9);
  // G*: the first imagined node is the true next room
  ASSERT_FALSE(recs[0].prediction.empty());
  EXPECT_EQ(argmax_code(recs[0].prediction.subgoal()), 'k');
  EXPECT_EQ(recs[0].prediction.nodes[0].true_region, 1);
  // scene graph: three levels, rooms from true membership (P*)
  const SceneGraph& g = recs.back().graph;
  EXPECT_EQ(g.rooms.size(), 2u);
  EXPECT_EQ(g.room_edges.size(), 1u);
  // every logit is the sum of the terms the record shows for it (the action-score panel's split)
  for (const StepRecord& r : recs) {
    for (const CandidateRecord& c : r.candidates) {
      // goal in view, subgoal in view (when G imagines a room), frontier, progress
      ASSERT_EQ(c.terms.size(), r.prediction.empty() ? 3u : 4u);
      double sum = 0;
      for (const auto& [name, v] : c.terms) sum += v;
      EXPECT_NEAR(sum, c.logit, 1e-12);
      EXPECT_EQ(c.terms[c.terms.size() - 2].first, "frontier");
      EXPECT_EQ(c.terms[c.terms.size() - 2].second, c.visited ? 0.0 : 0.5) << "the frontier bonus";
    }
    double stop = 0;
    for (const auto& [name, v] : r.stop_terms) stop += v;
    EXPECT_NEAR(stop, r.stop_logit, 1e-12);
  }
}

TEST(Agent, ObjectGoalOutOfStepsStillGroundsAnObjectFromWhereItEnded) {
  const auto b = generated();
  const sim::Simulator w = world(b);
  int tried = 0, grounded = 0;
  for (const sim::Object& target : b->objects) {
    if (tried == 6) break;
    const char goal = b->region_code(target.region);
    Episode e;
    for (const Episode& g : generated_episodes(40))
      if (g.goal_region_label != goal) e = g;
    if (e.path.empty()) continue;
    e.obj_id = target.id;
    e.goal_object_class = target.cls;
    e.goal_region_label = goal;
    Agent a = agent(w, e, 0, config("G*,P*,M", 1), modules("G*,P*,M"));
    run(a);
    if (a.stopped()) continue;  // a timeout is what this checks
    ++tried;
    sim::Simulator probe(w);
    const sim::Observation end = probe.reset({b->nav.viewpoints[a.trajectory().back()].id, 0.0});
    if (end.objects.empty()) {
      EXPECT_FALSE(a.grounded_object().has_value());
      continue;
    }
    // the documented rule: the nearest visible object of the goal class, else the nearest
    const sim::VisibleObject* pick = nullptr;
    for (const sim::VisibleObject& o : end.objects) {
      const bool better = !pick || (o.cls == target.cls) > (pick->cls == target.cls) ||
                          ((o.cls == target.cls) == (pick->cls == target.cls) && o.distance < pick->distance);
      if (better) pick = &o;
    }
    ASSERT_TRUE(a.grounded_object().has_value());
    EXPECT_EQ(*a.grounded_object(), pick->id);
    ++grounded;
  }
  EXPECT_GE(tried, 3);
  EXPECT_GE(grounded, 1);
}

TEST(Agent, StopIsNeverChosenWhileMasked) {
  int masked_stops = 0;
  for (const Episode& e : generated_episodes(30))
    for (const char* spec : {"G,P", "G,P,M", "baseline"}) {
      Agent a = agent(world(generated()), e, 0, config(spec, 15), modules(spec));
      for (const StepRecord& r : run(a)) {
        if (r.stop_masked) {
          ++masked_stops;
          EXPECT_NE(r.chosen, -1) << e.path_id << " " << spec << " step " << r.step;
          EXPECT_EQ(r.stop_prob, 0.0);
        }
        for (const CandidateRecord& c : r.candidates)
          if (c.masked) EXPECT_EQ(c.prob, 0.0);
        if (r.chosen >= 0) EXPECT_FALSE(r.candidates[r.chosen].masked);
      }
    }
  EXPECT_GT(masked_stops, 0) << "the P rule never fired: the test checks nothing";
}

TEST(Agent, NoRevisitWhileAnUnvisitedCandidateExists) {
  int checked = 0;
  for (const Episode& e : generated_episodes(30)) {
    Agent a = agent(world(generated()), e, 0, config("G,M", 30), modules("G,M"));
    for (const StepRecord& r : run(a)) {
      bool unvisited = false;
      for (const CandidateRecord& c : r.candidates) unvisited = unvisited || !c.visited;
      if (unvisited && r.chosen >= 0) {
        EXPECT_FALSE(r.candidates[r.chosen].visited) << e.path_id << " step " << r.step;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(Agent, BacktrackingReachesTheNearestFrontier) {
  // 0-1-2-3 along x; 1 has an unvisited branch 4, 0 has an unvisited branch 5 (farther from 3)
  const auto b = test::toy_building({{0, 0, 0, 'h'}, {2, 0, 0, 'h'}, {4, 0, 0, 'h'}, {6, 0, 0, 'h'},
                                     {2, 2, 1, 'b'}, {0, 2, 2, 'o'}},
                                    {{0, 1}, {1, 2}, {2, 3}, {1, 4}, {0, 5}});
  KnownMap m;
  for (int v : {0, 1, 2, 3}) m.visits[v] = 1;
  m.neighbours[0] = {1, 5};
  m.neighbours[1] = {0, 2, 4};
  m.neighbours[2] = {1, 3};
  m.neighbours[3] = {2};
  for (int v = 0; v < b->nav.size(); ++v) m.positions[v] = b->nav.viewpoints[v].position;  // as observed
  EXPECT_EQ(m.backtrack_hop(3), 2);  // towards 1, the nearest frontier
  EXPECT_EQ(m.backtrack_hop(2), 1);
  m.visits[4] = 1;
  m.neighbours[4] = {1};
  EXPECT_EQ(m.backtrack_hop(3), 2);  // now towards 0 (frontier 5), through 2 and 1
  m.visits[5] = 1;
  m.neighbours[5] = {0};
  EXPECT_EQ(m.backtrack_hop(3), -1);  // nothing left to explore

  // In the loop: with M, an agent in the dead end 3 whose candidates are all visited walks back.
  const Episode e = toy_episode(*b, 0, 'o');
  Agent a = agent(world(b), e, 0, config("P*,M"), modules("P*,M"));
  a.step(std::string("vp1"));
  a.step(std::string("vp2"));
  a.step(std::string("vp3"));
  const StepRecord r = a.step();  // at 3: only candidate 2, visited → backtrack
  ASSERT_GE(r.chosen, 0);
  EXPECT_EQ(r.candidates[r.chosen].viewpoint, "vp2");
}

TEST(Agent, RandomAgentMatchesItsExpectedSuccess) {
  // v0 (h) - v1 (k) - v2 (h); start v0, goal k, 3 hops at most.
  const auto b = test::toy_building({{0, 0, 0, 'h'}, {2, 0, 1, 'k'}, {4, 0, 2, 'h'}}, {{0, 1}, {1, 2}});
  // Exact success probability by enumeration: uniform over candidates and STOP.
  std::function<double(int, int)> p_success = [&](int v, int hops_left) -> double {
    if (hops_left == 0) return v == 1 ? 1.0 : 0.0;
    const auto nb = b->nav.neighbours(v);
    const double choices = nb.size() + 1.0;
    double p = (v == 1 ? 1.0 : 0.0) / choices;  // STOP here
    for (int u : nb) p += p_success(u, hops_left - 1) / choices;
    return p;
  };
  const double expected = p_success(0, 3);
  const int n = 4000;
  int successes = 0;
  Episode e = toy_episode(*b, 0, 'k');
  e.instructions.assign(n, "go to the kitchen");
  const auto w = world(b);
  for (int k = 0; k < n; ++k) {
    Agent a = agent(w, e, k, config("random", 3, 5), modules("random"));
    run(a);
    successes += b->nav.viewpoints[a.trajectory().back()].region_code == 'k';
  }
  const double sr = static_cast<double>(successes) / n;
  const double sigma = std::sqrt(expected * (1 - expected) / n);
  EXPECT_NEAR(sr, expected, 4 * sigma) << "expected " << expected;
}

TEST(Agent, ForcedActionBranchesTheAgent) {
  const Episode e = generated_episodes(1).front();
  Agent a = agent(world(generated()), e, 0, config("G,P,M"), modules("G,P,M"));
  a.step();
  Agent branch = a;  // the debugger's branch point
  const StepRecord normal = a.step();
  ASSERT_GE(normal.candidates.size(), 1u);
  // force a candidate other than the agent's own choice when there is one
  std::string force = normal.candidates.front().viewpoint;
  if (normal.candidates.size() > 1 && normal.chosen == 0) force = normal.candidates[1].viewpoint;
  const StepRecord forced = branch.step(force);
  EXPECT_TRUE(forced.forced);
  EXPECT_EQ(forced.chosen_viewpoint(), force);
  EXPECT_EQ(branch.observation().viewpoint, force);
  EXPECT_EQ(a.trajectory().size(), branch.trajectory().size());
  EXPECT_THROW(branch.step(std::string("not-a-candidate")), sim::Error);
}

TEST(Perception, NoisyOracleErrsOnTwelvePercentOfMappingDecisionsHoweverManyCameras) {
  // The noisy oracle's same-room error is per decision (join the best-scoring earlier camera when
  // > 0.5): a camera scored against many earlier ones must not merge more often than against few.
  const auto& b = *generated();
  const auto noisy = make_noisy_oracle_perception();
  const sim::Simulator w = world(generated());
  const auto truth = GroundTruth::of(w);
  std::vector<int> labelled;
  for (int v = 0; v < b.nav.size(); ++v)
    if (b.nav.viewpoints[v].region_index >= 0) labelled.push_back(v);
  ASSERT_GE(labelled.size(), 12u);
  for (size_t k : {size_t{2}, size_t{10}}) {
    int decisions = 0, wrong = 0;
    for (uint64_t seed = 0; seed < 40; ++seed)
      for (size_t i = k; i < labelled.size(); ++i) {
        const int vp = labelled[i];
        const std::vector<int> others(labelled.begin() + static_cast<long>(i - k), labelled.begin() + static_cast<long>(i));
        const std::vector<double> s = noisy->same_room({truth.get(), vp, nullptr, seed}, others);
        ASSERT_EQ(s.size(), others.size());
        int best = -1;
        double top = 0.5;
        bool has_same = false;
        for (size_t j = 0; j < others.size(); ++j) {
          has_same = has_same || b.nav.viewpoints[others[j]].region_index == b.nav.viewpoints[vp].region_index;
          if (s[j] > top) top = s[j], best = others[j];
        }
        const bool right = has_same ? best >= 0 && b.nav.viewpoints[best].region_index == b.nav.viewpoints[vp].region_index
                                    : best < 0;
        ++decisions;
        wrong += !right;
      }
    EXPECT_NEAR(static_cast<double>(wrong) / decisions, 0.12, 0.04) << k << " earlier cameras, " << decisions << " decisions";
  }
}

TEST(Perception, NoisyOracleIsCalibratedToSeventyPercentWithSimilarErrors) {
  // The matrix itself: 70 % on the diagonal of every row, rows sum to one.
  const auto& m = noisy_confusion_matrix();
  for (const auto& row : m) {
    double sum = 0.0;
    for (double x : row) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  // Sampled on a generated building: class-averaged top-1 ≈ 70 %, and most errors fall within the
  // true type's similarity group.
  const auto& b = *generated();
  const auto noisy = make_noisy_oracle_perception();
  const sim::Simulator w = world(generated());
  const auto gt_handle = GroundTruth::of(w);
  std::map<char, std::pair<int, int>> per_class;  // code → (correct, total)
  int errors = 0, in_group = 0;
  for (uint64_t seed = 0; seed < 60; ++seed)
    for (int v = 0; v < b.nav.size(); ++v) {
      const char truth = b.nav.viewpoints[v].region_code;
      const char seen = argmax_code(noisy->classify({gt_handle.get(), v, nullptr, seed}));
      auto& pc = per_class[truth];
      ++pc.second;
      if (seen == truth) {
        ++pc.first;
        continue;
      }
      ++errors;
      for (const auto& g : similarity_groups())
        if (g.find(truth) != std::string::npos && g.find(seen) != std::string::npos) ++in_group;
    }
  double avg = 0.0;
  for (const auto& [code, ct] : per_class) avg += static_cast<double>(ct.first) / ct.second;
  avg /= per_class.size();
  EXPECT_NEAR(avg, 0.70, 0.03);
  EXPECT_GT(static_cast<double>(in_group) / errors, 0.6);
  // Ground truth is exact; the same seed sees the same thing.
  const auto gt = make_ground_truth_perception();
  EXPECT_EQ(argmax_code(gt->classify({gt_handle.get(), 3, nullptr, 0})), b.nav.viewpoints[3].region_code);
  EXPECT_EQ(noisy->classify({gt_handle.get(), 3, nullptr, 7}), noisy->classify({gt_handle.get(), 3, nullptr, 7}));
}

// The learned slot's room-level join rule (docs/engine.md, Mapping), by hand.
namespace {
struct FixedScores final : Perception {
  CameraPercept perceive(const sim::Observation&) const override { return {}; }
  ClassDistribution view(const sim::Observation&, const sim::Candidate&) const override { return {}; }
  std::vector<double> same_room(const CameraMemory&, const std::vector<CameraMemory>&) const override { return {}; }
  std::string name() const override { return "fixed"; }
  std::pair<int, int> panorama_size() const override { return {64, 32}; }
};
ClassDistribution dist(std::initializer_list<std::pair<char, double>> p) {
  ClassDistribution d(sim::kNumRegionCodes, 0.0);
  for (const auto& [c, v] : p) d[static_cast<size_t>(*sim::region_code_index(c))] = v;
  return d;
}
}  // namespace

TEST(Mapping, LearnedRoomScoreIsTheMeanCameraScoreTimesTheTypeAgreement) {
  EXPECT_NEAR(type_agreement(dist({{'k', 1.0}}), dist({{'k', 1.0}})), 1.0, 1e-12);
  EXPECT_NEAR(type_agreement(dist({{'k', 1.0}}), dist({{'b', 1.0}})), 0.0, 1e-12);
  EXPECT_NEAR(type_agreement(dist({{'k', 0.5}, {'d', 0.5}}), dist({{'k', 0.5}, {'b', 0.5}})), 0.5, 1e-12);
  const ClassDistribution here = dist({{'k', 0.8}, {'d', 0.2}});
  const ClassDistribution kitchen = dist({{'k', 1.0}}), bedroom = dist({{'b', 0.9}, {'k', 0.1}});
  std::vector<RoomMemory> rooms(2);
  rooms[0].camera_scores = {0.9, 0.5};  // mean 0.7
  rooms[0].probs = &kitchen;
  rooms[1].camera_scores = {0.99};  // one near-certain pair score, but another type
  rooms[1].probs = &bedroom;
  const std::vector<double> s = FixedScores().room_scores(here, rooms);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0], 0.7 * std::sqrt(0.8), 1e-12);
  EXPECT_NEAR(s[1], 0.99 * std::sqrt(0.8 * 0.1), 1e-12);
  EXPECT_LT(s[1], kSameRoomThreshold);  // the camera does not join the bedroom
  EXPECT_GT(s[0], kSameRoomThreshold);
}

TEST(Mapping, OraclesJoinTheRoomOfTheirBestCamera) {
  // P*: true membership, so every camera of a room is in one room node and room scores are 0/1
  const auto b = test::toy_building(
      {{0, 0, 0, 'h'}, {2, 0, 0, 'h'}, {4, 0, 1, 'k'}, {6, 0, 1, 'k'}, {2, 2, 2, 'b'}}, {{0, 1}, {1, 2}, {2, 3}, {1, 4}});
  Agent a = agent(world(b), toy_episode(*b, 0, 'k'), 0, config("G*,P*,M"), modules("G*,P*,M"));
  const auto recs = run(a);
  for (const StepRecord& r : recs) {
    if (!r.new_camera || r.room_scores.empty()) continue;
    for (const auto& [room, score] : r.room_scores) {
      double best = 0.0;
      for (const auto& [cam, s] : r.same_room)
        if (r.graph.cameras[static_cast<size_t>(cam)].room == room) best = std::max(best, s);
      EXPECT_DOUBLE_EQ(score, best);
    }
  }
  EXPECT_EQ(recs.back().graph.rooms.size(), 2u);
}
