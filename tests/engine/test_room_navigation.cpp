// The room-level Area-Goal task (engine/room_navigation.h): episode pairing, success, SPL,
// teacher, the map rule, and student-forcing training of the learned navigator
// (models/navigator_net.h) against hand-computed values on fixture graphs.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>

#include "core/error.h"
#include "engine/navigator.h"
#include "engine/room_navigation.h"
#include "sim/region_codes.h"

using namespace toponav;
using namespace toponav::engine;

namespace {

int T(char c) { return *sim::region_code_index(c); }

PredictorGraph graph_of(std::vector<int> type, const std::vector<std::pair<int, int>>& edges, std::string name = "fixture") {
  PredictorGraph g;
  g.building = std::move(name);
  g.type = std::move(type);
  g.adjacent.assign(g.type.size(), {});
  for (auto [a, b] : edges) g.adjacent[static_cast<size_t>(a)].push_back(b), g.adjacent[static_cast<size_t>(b)].push_back(a);
  for (auto& a : g.adjacent) std::sort(a.begin(), a.end());
  return g;
}

/// hallway 0 — kitchen 1, hallway 0 — bedroom 2 — kitchen 3.
PredictorGraph house() { return graph_of({T('h'), T('k'), T('b'), T('k')}, {{0, 1}, {0, 2}, {2, 3}}); }

/// `count` houses: a chain of 2–4 hallways, a bedroom (dead end) off each, and the kitchen off
/// one hallway drawn at random: learnable, since the kitchen always hangs off a hallway.
std::vector<PredictorGraph> hallway_houses(models::Rng& rng, int count) {
  std::vector<PredictorGraph> out;
  for (int k = 0; k < count; ++k) {
    const int halls = 2 + rng.index(3);
    std::vector<int> type;
    std::vector<std::pair<int, int>> edges;
    for (int i = 0; i < halls; ++i) {
      type.push_back(T('h'));
      if (i > 0) edges.emplace_back(i - 1, i);
    }
    const int kitchen_at = rng.index(halls);
    for (int i = 0; i < halls; ++i) {
      const int n = static_cast<int>(type.size());
      type.push_back(T('b'));
      edges.emplace_back(i, n);
      if (i == kitchen_at) {
        type.push_back(T('k'));
        edges.emplace_back(i, n + 1);
      }
    }
    out.push_back(graph_of(type, edges, "g" + std::to_string(k)));
  }
  return out;
}

/// Plays a fixed list of action indices (candidate index, or the candidates' count for STOP),
/// and remembers what it was shown.
class ScriptedPolicy final : public RoomPolicy {
 public:
  explicit ScriptedPolicy(std::deque<int> actions) : actions_(std::move(actions)) {}
  std::vector<double> scores(const RoomView& v) override {
    views.push_back(v);
    std::vector<double> s(v.candidates.size() + 1, 0.0);
    const int a = actions_.empty() ? static_cast<int>(v.candidates.size()) : actions_.front();
    if (!actions_.empty()) actions_.pop_front();
    s[static_cast<size_t>(a)] = 1.0;
    return s;
  }
  std::vector<RoomView> views;

 private:
  std::deque<int> actions_;
};

}  // namespace

TEST(RoomNavigation, EpisodesPairEveryRoomWithEveryOtherReachableType) {
  const std::vector<RoomEpisode> e = room_episodes({house()});
  // every room has two types other than its own among {h, k, b}
  ASSERT_EQ(e.size(), 8u);
  const std::vector<std::pair<int, char>> want = {{0, 'k'}, {0, 'b'}, {1, 'h'}, {1, 'b'},
                                                  {2, 'h'}, {2, 'k'}, {3, 'h'}, {3, 'b'}};
  std::vector<std::pair<int, char>> got;
  for (const RoomEpisode& x : e) got.emplace_back(x.start, sim::kRegionCodes[static_cast<size_t>(x.goal)].code);
  // types ascend by class index within a room
  std::vector<std::pair<int, char>> sorted_want = want;
  std::sort(sorted_want.begin(), sorted_want.end(), [](auto a, auto b) {
    return a.first != b.first ? a.first < b.first : T(a.second) < T(b.second);
  });
  EXPECT_EQ(got, sorted_want);
  // a type only reachable across a missing edge is not paired
  const PredictorGraph split = graph_of({T('h'), T('k'), T('b')}, {{0, 1}});
  const std::vector<RoomEpisode> s = room_episodes({split});
  EXPECT_EQ(s.size(), 2u);  // 0 → k, 1 → h; room 2 is alone with its own type
  EXPECT_EQ(hops_to_type(house(), T('k')), (std::vector<int>{1, 0, 1, 0}));
}

TEST(RoomNavigation, SuccessSplAndTeacherByHand) {
  const PredictorGraph g = house();
  RoomRunConfig c;
  c.max_steps = 15;
  {  // 2 → 0 → 1 (kitchen), STOP: ℓ = 2 = hops → SPL 1
    ScriptedPolicy p({0, 0});
    const RoomRun r = run_room_episode(g, {0, 2, T('k')}, p, c);
    EXPECT_EQ(r.rooms, (std::vector<int>{2, 0, 1}));
    EXPECT_TRUE(r.stopped);
    EXPECT_TRUE(r.success);
    EXPECT_EQ(r.hops, 2);
    EXPECT_EQ(r.shortest, 2);
    EXPECT_DOUBLE_EQ(r.spl, 1.0);
    // teacher from the bedroom: the kitchen next door (index 1 of {0, 3}); from the hallway:
    // kitchen 1 (index 0 of {1, 2}); in the kitchen: STOP (index 1 = the candidates' count)
    EXPECT_EQ(r.teacher, (std::vector<int>{1, 0, 1}));
    EXPECT_EQ(r.actions, (std::vector<int>{0, 0, 1}));
  }
  {  // 2 → 0 → 2 → 3, STOP: stops in kitchen 3, ℓ = 1, 3 hops → SPL 1/3
    ScriptedPolicy p({0, 1, 1});
    const RoomRun r = run_room_episode(g, {0, 2, T('k')}, p, c);
    EXPECT_EQ(r.rooms, (std::vector<int>{2, 0, 2, 3}));
    EXPECT_TRUE(r.success);
    EXPECT_NEAR(r.spl, 1.0 / 3.0, 1e-12);
  }
  {  // STOP at once in the bedroom: failure, SPL 0
    ScriptedPolicy p({2});
    const RoomRun r = run_room_episode(g, {0, 2, T('k')}, p, c);
    EXPECT_TRUE(r.stopped);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.spl, 0.0);
  }
  {  // out of steps in a kitchen: the final room is scored (DESIGN), not stopped
    c.max_steps = 2;
    ScriptedPolicy p({0, 0});
    const RoomRun r = run_room_episode(g, {0, 2, T('k')}, p, c);
    EXPECT_FALSE(r.stopped);
    EXPECT_TRUE(r.success);
    EXPECT_EQ(r.hops, 2);
  }
  // an episode whose goal is the start's own type, or unreachable, is refused
  ScriptedPolicy p({});
  EXPECT_THROW(run_room_episode(g, {0, 2, T('b')}, p, c), toponav::Error);
  EXPECT_THROW(run_room_episode(g, {0, 2, T('l')}, p, c), toponav::Error);
}

TEST(RoomNavigation, PerceptionAndKnownGraph) {
  const PredictorGraph g = house();
  RoomRunConfig c;
  ScriptedPolicy p({1, 0});  // 0 → 2 → 0
  run_room_episode(g, {0, 0, T('k')}, p, c);
  ASSERT_EQ(p.views.size(), 3u);
  // perfect perception: one-hot true types of the current room and of each adjacent room
  EXPECT_EQ(p.views[0].current[static_cast<size_t>(T('h'))], 1.0);
  EXPECT_EQ(p.views[0].candidates[0][static_cast<size_t>(T('k'))], 1.0);
  EXPECT_EQ(p.views[0].candidates[1][static_cast<size_t>(T('b'))], 1.0);
  // the known graph holds the rooms entered and the edges walked, nothing else
  EXPECT_EQ(p.views[1].known->rooms.size(), 2u);
  EXPECT_EQ(p.views[2].known_visits, (std::vector<int>{2, 1}));
  EXPECT_EQ(p.views[2].candidate_visits, (std::vector<int>{0, 1}));  // kitchen unvisited, bedroom once
  // noisy perception: same draws for the same seed, distributions that sum to one
  c.perfect = false;
  ScriptedPolicy a({1, 0}), b({1, 0});
  run_room_episode(g, {0, 0, T('k')}, a, c);
  run_room_episode(g, {0, 0, T('k')}, b, c);
  for (size_t s = 0; s < a.views.size(); ++s) {
    EXPECT_EQ(a.views[s].candidates, b.views[s].candidates);
    double sum = 0;
    for (double x : a.views[s].current) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-9);
  }
  // the start room seen again from inside looks as it did
  EXPECT_EQ(a.views[0].current, a.views[2].current);
}

TEST(RoomNavigation, MapRuleMasksVisitedRoomsThenBacktracks) {
  // hallway 1 between hallway 0 and a dead-end bedroom 2; the kitchen 3 is off hallway 0.
  const PredictorGraph g = graph_of({T('h'), T('h'), T('b'), T('k')}, {{0, 1}, {1, 2}, {0, 3}});
  // prefers the highest candidate index and never stops
  class LastPolicy final : public RoomPolicy {
   public:
    std::vector<double> scores(const RoomView& v) override {
      std::vector<double> s;
      for (size_t i = 0; i < v.candidates.size(); ++i) s.push_back(static_cast<double>(i));
      s.push_back(-1.0);
      return s;
    }
  } last;
  RoomRunConfig c;
  c.max_steps = 4;
  // without M it shuttles between the hallway and the dead end
  EXPECT_EQ(run_room_episode(g, {0, 1, T('k')}, last, c).rooms, (std::vector<int>{1, 2, 1, 2, 1}));
  // with M: into the dead end, back to hallway 1 (the nearest room with an unvisited exit),
  // past the visited bedroom to hallway 0, then to the unvisited kitchen
  c.map_rule = true;
  EXPECT_EQ(run_room_episode(g, {0, 1, T('k')}, last, c).rooms, (std::vector<int>{1, 2, 1, 0, 3}));
}

TEST(RoomNavigation, StudentForcingLowersTheLossAndBeatsRandom) {
  // Houses where the kitchen always hangs off a hallway and bedrooms are dead ends: learnable.
  models::Rng rng(7);
  const std::vector<PredictorGraph> all = hallway_houses(rng, 48);
  const std::vector<PredictorGraph> train(all.begin(), all.begin() + 36), test(all.begin() + 36, all.end());
  RoomRunConfig run;
  run.max_steps = 10;
  RoomTraining opt;
  opt.epochs = 4;
  opt.episodes_per_epoch = 200;
  opt.seed = 1;
  std::vector<float> curve;
  const models::NavigatorNet net = train_room_navigator(train, true, run, opt, &curve);
  ASSERT_EQ(curve.size(), 4u);
  EXPECT_LT(curve.back(), 0.7f * curve.front());
  auto score = [&](RoomPolicy& p) {
    std::vector<RoomRun> runs;
    for (const RoomEpisode& e : room_episodes(test)) runs.push_back(run_room_episode(test[static_cast<size_t>(e.graph)], e, p, run));
    return score_room_runs(runs);
  };
  LearnedRoomPolicy learned(net, false);
  const auto random = make_random_room_policy(0);
  const RoomScores sl = score(learned), sr = score(*random);
  EXPECT_GT(sl.episodes, 20);
  EXPECT_GT(sl.sr, sr.sr + 30.0) << "learned " << sl.sr << " random " << sr.sr;
  // same seed, same weights
  const models::NavigatorNet again = train_room_navigator(train, true, run, opt);
  const auto pa = net.all_params(), pb = again.all_params();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i].second->value.data, pb[i].second->value.data) << pa[i].first;
}

TEST(RoomNavigation, TypePriorCountsClosenessToEachType) {
  const std::vector<PredictorGraph> gs = {house()};
  const TypePrior p = count_type_prior(gs);
  // hallway 0 is one hop from a kitchen; bedroom 2 one hop; kitchens zero hops
  EXPECT_DOUBLE_EQ(p[static_cast<size_t>(T('h'))][static_cast<size_t>(T('k'))], 0.5);
  EXPECT_DOUBLE_EQ(p[static_cast<size_t>(T('k'))][static_cast<size_t>(T('k'))], 1.0);
  // kitchens to the bedroom: kitchen 3 is one hop, kitchen 1 two → mean of 1/2 and 1/3
  EXPECT_NEAR(p[static_cast<size_t>(T('k'))][static_cast<size_t>(T('b'))], (0.5 + 1.0 / 3.0) / 2.0, 1e-12);
}

TEST(Navigator, RuleLayersOnAnyScoresAndStudentForcingNeverPicksAMaskedAction) {
  // three candidates, the first visited (M masks it while others are unvisited); perception
  // one-hot bedroom, goal kitchen: P masks STOP
  StepRecord rec;
  rec.perception = one_hot('b');
  for (int i = 0; i < 3; ++i) {
    CandidateRecord c;
    c.index = i + 1;
    c.viewpoint = "v" + std::to_string(i + 1);
    c.visited = i == 0;
    c.logit = i == 0 ? 5.0 : 1.0 * i;
    rec.candidates.push_back(c);
  }
  rec.stop_logit = 9.0;
  AgentSpec spec;
  spec.stop_rule = spec.map_rule = true;
  NavigatorWeights w;
  KnownMap map;
  NavigatorInput in;
  in.spec = &spec, in.weights = &w, in.goal = 'k', in.map = &map, in.viewpoint = 0;
  StepRecord best = rec;
  EXPECT_EQ(apply_rules(best, in), 2);  // the best open one: candidate 2 (logit 2), not the masked 0 or STOP
  EXPECT_TRUE(best.stop_masked);
  EXPECT_TRUE(best.candidates[0].masked);
  EXPECT_NEAR(best.candidates[1].prob + best.candidates[2].prob, 1.0, 1e-12);
  for (double u : {0.0, 0.1, 0.26, 0.5, 0.9, 0.999999999}) {
    StepRecord r = rec;
    const int a = apply_rules(r, in, u);
    EXPECT_TRUE(a == 1 || a == 2) << u;
  }
  // cumulative: u below candidate 1's probability picks it
  StepRecord r = rec;
  apply_rules(r, in);
  EXPECT_EQ(apply_rules(r, in, r.candidates[1].prob * 0.5), 1);
}

TEST(RoomNavigation, AnUntrainedResidualNetRunsAsTheRuleItCorrects) {
  // the same house episodes, run by rule_dfs_prior and by an untrained residual net on its scores
  const std::vector<PredictorGraph> gs = {house(), graph_of({T('h'), T('b'), T('h'), T('k'), T('a')},
                                                            {{0, 1}, {0, 2}, {2, 3}, {2, 4}}, "second")};
  const auto prior = std::make_shared<const TypePrior>(count_type_prior(gs));
  models::Rng rng(3);
  models::NavigatorConfig nc = navigator_config(true);
  nc.residual = true;
  const models::NavigatorNet net(nc, rng);
  RoomRunConfig run;
  run.max_steps = 8;
  run.map_rule = true;
  const auto rule = make_prior_room_policy(prior);
  LearnedRoomPolicy residual(net, false, prior);
  int episodes = 0;
  for (const RoomEpisode& e : room_episodes(gs)) {
    const PredictorGraph& g = gs[static_cast<size_t>(e.graph)];
    const RoomRun a = run_room_episode(g, e, *rule, run), b = run_room_episode(g, e, residual, run);
    EXPECT_EQ(a.rooms, b.rooms);
    EXPECT_EQ(a.success, b.success);
    ++episodes;
  }
  EXPECT_GT(episodes, 5);
  // without the prior a residual net refuses to score
  LearnedRoomPolicy bare(net, false);
  EXPECT_THROW(run_room_episode(gs[0], room_episodes(gs)[0], bare, run), toponav::Error);
}

TEST(Navigator, MapProgressLeadsToKnownRoomsOfTheGoalTypeNotOfTheSubgoalType) {
  // hallway camera at viewpoint 0 (here), a second room's camera at viewpoint 2 with an unexplored
  // exit (4); candidates 1 (towards viewpoint 2) and 3 (away); G imagines a room of that second
  // room's type next. Known rooms of the subgoal's type are explored ones, not the imagined
  // next room: they must not pull the agent (they cost SR on val and MP3D val); a known room
  // of the goal's type must.
  for (const char second : {'b', 'k'}) {
    StepRecord rec;
    rec.graph.add_camera(0, "v0", Eigen::Vector3d(0, 0, 0), one_hot('h'), -1, 0);
    rec.graph.add_camera(2, "v2", Eigen::Vector3d(2, 0, 0), one_hot(second), -1, 1);
    rec.room = 0;
    rec.perception = one_hot('h');
    rec.prediction.nodes.push_back({one_hot('b'), -1});
    for (int vp : {1, 3}) {
      CandidateRecord c;
      c.index = vp;
      c.distance = 1.0;
      c.view = one_hot('h');
      rec.candidates.push_back(c);
    }
    KnownMap map;
    map.visits = {{0, 1}, {2, 1}};
    map.neighbours = {{0, {1, 3}}, {2, {1, 4}}};
    for (int vp = 0; vp <= 4; ++vp) map.positions[vp] = Eigen::Vector3d(vp == 3 ? -1 : vp, 0, 0);
    AgentSpec spec;
    spec.subgoal = spec.map_rule = true;
    NavigatorWeights w;
    NavigatorInput in;
    in.spec = &spec, in.weights = &w, in.goal = 'k', in.map = &map, in.viewpoint = 0;
    score_heuristic(rec, in);
    if (second == 'k') {
      EXPECT_DOUBLE_EQ(rec.candidates[0].progress, 1.0) << "towards the known kitchen";
      EXPECT_DOUBLE_EQ(rec.candidates[1].progress, -1.0);
    } else {
      EXPECT_EQ(rec.candidates[0].progress, 0.0) << "pulled towards the explored bedroom";
      EXPECT_EQ(rec.candidates[1].progress, 0.0);
    }
  }
}

TEST(RoomNavigation, ForcedActionsAreTakenFirstAndAClosedOneIsRefused) {
  const PredictorGraph g = house();
  const RoomEpisode e{0, 0, T('k')};
  ScriptedPolicy kitchen_then_stop({0});  // scores the kitchen (candidate 0 of room 0) best, then STOP
  RoomRunConfig run;
  run.forced = {1};  // the bedroom
  const RoomRun r = run_room_episode(g, e, kitchen_then_stop, run);
  ASSERT_EQ(r.rooms.size(), 2u);
  EXPECT_EQ(r.rooms[1], 2);  // the forced bedroom, not the kitchen the policy scored best; then its STOP
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.actions[0], 1);
  // with M, a visited room is closed: forcing a return to it is refused
  RoomRunConfig back = run;
  back.map_rule = true;
  back.forced = {1, 0};  // bedroom, then straight back to the hallway (visited; the kitchen 3 is open)
  ScriptedPolicy any({});
  EXPECT_THROW(run_room_episode(g, e, any, back), toponav::Error);
}

TEST(RoomNavigation, RolloutImprovementRaisesTheGreedySuccessOfAnUntrainedNet) {
  models::Rng rng(11);
  const std::vector<PredictorGraph> gs = hallway_houses(rng, 24);
  RoomRunConfig run;
  run.max_steps = 6;
  auto greedy_sr = [&](const models::NavigatorNet& net) {
    LearnedRoomPolicy p(net, false);
    std::vector<RoomRun> runs;
    for (const RoomEpisode& e : room_episodes(gs)) runs.push_back(run_room_episode(gs[static_cast<size_t>(e.graph)], e, p, run));
    return score_room_runs(runs).sr;
  };
  RoomTraining opt;
  opt.epochs = 0;
  opt.improve_epochs = 6;
  opt.improve_lr = 1e-3f;
  opt.seed = 2;
  RoomImproveLog log;
  const models::NavigatorNet net = train_room_navigator(gs, true, run, opt, nullptr, {}, &log);
  ASSERT_EQ(log.greedy_sr.size(), 6u);
  ASSERT_EQ(log.best_sr.size(), 6u);
  for (size_t k = 0; k < 6; ++k) EXPECT_GE(log.best_sr[k], log.greedy_sr[k]);  // one better step never loses
  // the untrained net of the same seed, for comparison
  models::Rng init(2);
  const models::NavigatorNet untrained(navigator_config(true), init);
  const double before = greedy_sr(untrained), after = greedy_sr(net);
  EXPECT_GT(after, before + 20.0) << "before " << before << " after " << after;
  EXPECT_GT(log.greedy_sr.back(), log.greedy_sr.front());
  // neither phase given: refused
  RoomTraining none;
  none.epochs = 0;
  EXPECT_THROW(train_room_navigator(gs, true, run, none), toponav::Error);
}
