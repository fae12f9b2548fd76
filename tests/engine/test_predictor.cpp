// The graph predictor's data, evaluation, agent adapter and hindsight (engine/predictor_data.h,
// predictor_eval.h, predictor_training.h, learned_prediction.h, hindsight.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>

#include "core/error.h"
#include "engine/hindsight.h"
#include "engine/learned_prediction.h"
#include "engine/predictor_eval.h"
#include "engine/predictor_training.h"
#include "engine/type_markov.h"
#include "models/parallel.h"
#include "sim/region_codes.h"

using namespace toponav;
using namespace toponav::engine;

namespace {

PredictorGraph graph_of(std::vector<int> type, const std::vector<std::pair<int, int>>& edges) {
  PredictorGraph g;
  g.type = std::move(type);
  g.adjacent.assign(g.type.size(), {});
  for (auto [a, b] : edges) g.adjacent[static_cast<size_t>(a)].push_back(b), g.adjacent[static_cast<size_t>(b)].push_back(a);
  for (auto& a : g.adjacent) std::sort(a.begin(), a.end());
  return g;
}

/// Small houses with loops and branches: a spine of rooms 0..n-1 with shortcuts and leaves.
std::vector<PredictorGraph> loopy_graphs(int count, uint64_t seed) {
  models::Rng rng(seed);
  std::vector<PredictorGraph> out;
  for (int k = 0; k < count; ++k) {
    const int n = 5 + rng.index(6);
    std::vector<int> type;
    std::vector<std::pair<int, int>> edges;
    for (int i = 0; i < n; ++i) {
      type.push_back(rng.index(6));
      if (i > 0) edges.emplace_back(rng.index(i), i);
      if (i > 2 && rng.uniform() < 0.3) edges.emplace_back(i - 2, i);
    }
    out.push_back(graph_of(type, edges));
  }
  return out;
}

/// Two kinds of corridor, entries ('e') at both ends, hallways ('h') alternating with bedrooms
/// ('b') in one kind and with kitchens ('k') in the other. Which kind a building is shows in the
/// observed rooms, not in the current room: after a hallway a first-order chain can only guess.
std::vector<PredictorGraph> pattern_graphs(int count, uint64_t seed) {
  const int E = *sim::region_code_index('e'), H = *sim::region_code_index('h');
  models::Rng rng(seed);
  std::vector<PredictorGraph> out;
  for (int k = 0; k < count; ++k) {
    const int n = 7 + rng.index(5);
    const int room = *sim::region_code_index(k % 2 ? 'b' : 'k');
    std::vector<int> type;
    std::vector<std::pair<int, int>> edges;
    for (int i = 0; i < n; ++i) {
      type.push_back(i == 0 || i == n - 1 ? E : i % 2 ? H : room);
      if (i > 0) edges.emplace_back(i - 1, i);
    }
    out.push_back(graph_of(type, edges));
  }
  return out;
}

}  // namespace

TEST(PredictorData, SimplePathsAreSimpleAndComplete) {
  // a square 0-1-2-3-0 with a tail 2-4
  const PredictorGraph g = graph_of({0, 1, 2, 3, 4}, {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {2, 4}});
  auto paths = simple_paths(g, 0, 4, {}, 100, 10);
  std::sort(paths.begin(), paths.end());
  EXPECT_EQ(paths, (std::vector<std::vector<int>>{{1, 2, 4}, {3, 2, 4}}));
  std::vector<bool> blocked(5, false);
  blocked[1] = true;
  EXPECT_EQ(simple_paths(g, 0, 4, blocked, 100, 10), (std::vector<std::vector<int>>{{3, 2, 4}}));
  EXPECT_EQ(simple_paths(g, 0, 4, {}, 1, 10).size(), 1u);   // the limit
  EXPECT_TRUE(simple_paths(g, 0, 4, {}, 100, 2).empty());  // too long for 2 rooms
}

TEST(PredictorData, SamplesAreSimplePathsWithAConnectedPrefixAndAnAdjacentTarget) {
  const auto graphs = loopy_graphs(30, 1);
  models::Rng rng(2);
  SampleOptions o;
  int soft = 0;
  for (int i = 0; i < 500; ++i) {
    const PredictorSample s = draw_sample(graphs, rng, o);
    const PredictorGraph& g = graphs[static_cast<size_t>(s.graph)];
    ASSERT_GE(s.path.size(), 2u);
    EXPECT_EQ(std::set<int>(s.path.begin(), s.path.end()).size(), s.path.size()) << "a room twice on the path";
    for (size_t k = 1; k < s.path.size(); ++k) EXPECT_TRUE(g.linked(s.path[k - 1], s.path[k])) << "not a path";
    ASSERT_GE(s.observed, 1);
    ASSERT_LT(s.observed, static_cast<int>(s.path.size()));
    // the observation: the prefix as a chain, connected, ending in the current room
    EXPECT_EQ(s.input.observed, s.observed);
    EXPECT_EQ(s.input.current, s.observed - 1);
    EXPECT_EQ(s.input.edges.size(), static_cast<size_t>(s.observed - 1));
    for (size_t k = 0; k < s.input.edges.size(); ++k) EXPECT_EQ(s.input.edges[k], std::make_pair(int(k), int(k) + 1));
    EXPECT_EQ(s.input.destination, g.type[static_cast<size_t>(s.path.back())]);
    bool one_hot = true;
    for (int r = 0; r < s.observed; ++r) {
      double sum = 0;
      for (int c = 0; c < o.classes; ++c) {
        const float v = s.input.features[static_cast<size_t>(r * o.classes + c)];
        sum += v;
        if (v != 0.0f && v != 1.0f) one_hot = false;
      }
      EXPECT_NEAR(sum, 1.0, 1e-4);
    }
    soft += !one_hot;
    // the target: the path's next rooms, at most B; the first linked to the current room
    const size_t valid = std::min<size_t>(s.path.size() - static_cast<size_t>(s.observed), static_cast<size_t>(o.new_nodes));
    ASSERT_EQ(s.target.classes.size(), valid);
    for (size_t t = 0; t < valid; ++t) {
      EXPECT_EQ(s.target.classes[t], g.type[static_cast<size_t>(s.path[static_cast<size_t>(s.observed) + t])]);
      const auto& l = s.target.links[t];
      EXPECT_NE(std::find(l.begin(), l.end(), s.observed - 1 + static_cast<int>(t)), l.end()) << "not linked to the room before";
    }
  }
  EXPECT_GT(soft, 150);  // about half the samples carry noisy distributions
  EXPECT_LT(soft, 350);
}

TEST(PredictorEval, ScoresTheBestContinuation) {
  // observed 2 rooms; two continuations of 2 rooms: (1, 2) and (0, 2)
  models::CggnTarget a{{1, 2}, {{1}, {2}}}, b{{0, 2}, {{1}, {0, 2}}};
  GeneratedGraph g;
  g.node_probs = {{0.1f, 0.6f, 0.3f}, {0.2f, 0.1f, 0.7f}};  // top-1: 1 then 2 = continuation a
  // pairs: node 0 with rooms 0, 1; node 1 with rooms 0, 1 and node 0 (index 2)
  g.edges = {false, true, false, false, true};
  double s[6] = {0, 0, 0, 0, 0, 0};
  score_sample(g, 2, {b, a}, s);
  EXPECT_DOUBLE_EQ(s[0], 1.0);  // a matches both nodes
  EXPECT_DOUBLE_EQ(s[1], 1.0);
  EXPECT_DOUBLE_EQ(s[3], 5.0);  // five entries of a's rows
  EXPECT_DOUBLE_EQ(s[2], 5.0);  // all agree with a
  EXPECT_DOUBLE_EQ(s[5], 2.0);
  EXPECT_DOUBLE_EQ(s[4], 2.0);
  // against b alone: node 0 wrong (1 vs 0), node 1 right; edges judged on b's links
  double t[6] = {0, 0, 0, 0, 0, 0};
  score_sample(g, 2, {b}, t);
  EXPECT_DOUBLE_EQ(t[0], 0.5);
  EXPECT_DOUBLE_EQ(t[5], 3.0);  // b: node 0 - room 1, node 1 - room 0 and node 0
  EXPECT_DOUBLE_EQ(t[4], 2.0);  // found: node 0 - room 1, node 1 - node 0
}

TEST(PredictorTraining, LearnsWhatATypeMarkovChainCannot) {
  const auto train = pattern_graphs(40, 3), held_out = pattern_graphs(20, 4);
  TypeMarkovTable table;
  for (const auto& g : train) table.add(g.type, g.adjacent);
  models::CggnConfig c;
  c.max_nodes = 12, c.new_nodes = 3, c.hidden = 16, c.layers = 3, c.mixtures = 2, c.node_hidden = 16;
  PredictorTraining opt;
  opt.iterations = 1000, opt.batch = 30, opt.seed = 1, opt.val_every = 100;
  PredictorTrainLog log;
  const models::Cggn net = train_predictor(train, {}, c, opt, &log);
  ASSERT_EQ(log.batch_loss.size(), static_cast<size_t>(opt.iterations));
  const PredictorEvaluation e = evaluate_predictor(held_out, net, table.probabilities(), 300, 5);
  EXPECT_EQ(e.nodes, 3);
  std::printf("cggn %.1f / %.1f, type-markov %.1f / %.1f (node top-1 / edge recall)\n", e.cggn.node_top1, e.cggn.edge_recall,
              e.type_markov.node_top1, e.type_markov.edge_recall);
  EXPECT_GT(e.cggn.node_top1, e.type_markov.node_top1 + 10.0)
      << "cggn " << e.cggn.node_top1 << " vs type-markov " << e.type_markov.node_top1;
  EXPECT_GT(e.cggn.edge_recall, 80.0);
}

namespace {
/// A tiny CGGN trained on small loopy graphs, its weights flattened (the determinism tests).
std::vector<float> tiny_trained_weights(const PredictorTraining& opt, bool validate) {
  const auto train = loopy_graphs(20, 6);
  models::CggnConfig c;
  c.max_nodes = 12, c.new_nodes = 3, c.hidden = 8, c.layers = 2, c.mixtures = 2, c.node_hidden = 8;
  const models::Cggn net = train_predictor(train, validate ? train : std::vector<PredictorGraph>{}, c, opt, nullptr);
  std::vector<float> all;
  for (const auto& [name, v] : net.trainable()) all.insert(all.end(), v->value.data.begin(), v->value.data.end());
  return all;
}
}  // namespace

TEST(PredictorTraining, SameSeedSameWeightsForOneAndTwoThreads) {
  PredictorTraining opt;
  opt.iterations = 5, opt.batch = 60, opt.seed = 9;
  auto weights = [&](int threads) {
    models::set_num_threads(threads);
    const auto w = tiny_trained_weights(opt, true);
    models::set_num_threads(0);
    return w;
  };
  EXPECT_EQ(weights(1), weights(2));
}

TEST(PredictorTraining, ScheduleAndWeightDecayChangeTheWeightsAndBadValuesAreRefused) {
  PredictorTraining opt;
  opt.iterations = 6, opt.batch = 20, opt.seed = 9;
  auto weights = [&](float lr_final) {
    PredictorTraining o = opt;
    o.lr_final = lr_final;
    return tiny_trained_weights(o, false);
  };
  const auto constant = weights(1.0f), decayed = weights(0.1f);
  EXPECT_NE(constant, decayed);
  EXPECT_EQ(decayed, weights(0.1f)) << "a schedule is as deterministic as the constant rate";
  for (float bad : {0.0f, -0.5f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
    PredictorTraining o = opt;
    o.lr_final = bad;
    EXPECT_THROW(tiny_trained_weights(o, false), toponav::Error) << bad;
  }
  PredictorTraining decayed_weights = opt;
  decayed_weights.weight_decay = 0.01f;
  EXPECT_NE(tiny_trained_weights(decayed_weights, false), constant);
  decayed_weights.weight_decay = -0.01f;
  EXPECT_THROW(tiny_trained_weights(decayed_weights, false), toponav::Error);
}

TEST(PredictorTraining, StartsFromGivenWeights) {
  PredictorTraining opt;
  opt.iterations = 5, opt.batch = 20, opt.seed = 9;
  const auto train = loopy_graphs(20, 6);
  models::CggnConfig c;
  c.max_nodes = 12, c.new_nodes = 3, c.hidden = 8, c.layers = 2, c.mixtures = 2, c.node_hidden = 8;
  auto flat = [](const models::Cggn& net) {
    std::vector<float> all;
    for (const auto& [name, v] : net.trainable()) all.insert(all.end(), v->value.data.begin(), v->value.data.end());
    return all;
  };
  // a random net of the same seed as the start is exactly the training from scratch
  models::Rng rng(opt.seed);
  EXPECT_EQ(flat(train_predictor(train, {}, models::Cggn(c, rng), opt, nullptr)), flat(train_predictor(train, {}, c, opt, nullptr)));
  // started from a trained net, the first batch (the same samples: same seed) already scores better
  PredictorTraining longer = opt;
  longer.iterations = 300, longer.seed = 3;
  models::Cggn trained = train_predictor(train, {}, c, longer, nullptr);
  PredictorTrainLog fresh, tuned;
  train_predictor(train, {}, c, opt, &fresh);
  const models::Cggn fine = train_predictor(train, {}, std::move(trained), opt, &tuned);
  ASSERT_FALSE(fresh.batch_loss.empty());
  EXPECT_LT(tuned.batch_loss.front(), 0.8f * fresh.batch_loss.front()) << tuned.batch_loss.front() << " vs " << fresh.batch_loss.front();
  EXPECT_EQ(fine.config().hidden, 8);
}

TEST(LearnedPrediction, InputFromTheSceneGraphAndOutputLayout) {
  SceneGraph sg;
  for (int r = 0; r < 4; ++r) {
    RoomNode room;
    room.id = r;
    room.probs = one_hot("hbkl"[r]);
    sg.rooms.push_back(room);
  }
  sg.room_edges = {{0, 1}, {1, 2}, {1, 3}};
  PredictionInput in;
  in.graph = &sg;
  in.current_room = 1;
  in.goal = 'd';
  models::CggnConfig c;
  c.hidden = 8, c.layers = 1, c.mixtures = 2, c.node_hidden = 8;
  const auto [g, rooms] = cggn_input(in, c);
  EXPECT_EQ(g.observed, 4);
  EXPECT_EQ(g.current, 1);
  EXPECT_EQ(g.destination, *sim::region_code_index('d'));
  EXPECT_EQ(g.edges.size(), 3u);
  EXPECT_EQ(g.features[static_cast<size_t>(2 * c.classes + *sim::region_code_index('k'))], 1.0f);
  // more rooms than the network takes: the nearest to the current room are kept
  c.max_nodes = 2;
  const auto [g2, rooms2] = cggn_input(in, c);
  EXPECT_EQ(g2.observed, 2);
  EXPECT_EQ(rooms2, (std::vector<int>{0, 1}));  // 0, 2, 3 are one hop from 1: the lowest index wins
  EXPECT_EQ(g2.current, 1);

  c.max_nodes = 40;
  models::Rng rng(3);
  const auto p = make_cggn_predictor(std::make_shared<const models::Cggn>(c, rng), "test net");
  EXPECT_NE(p->name().find("cggn"), std::string::npos);
  const Prediction out = p->predict(in);
  ASSERT_FALSE(out.nodes.empty());
  ASSERT_LE(out.nodes.size(), static_cast<size_t>(c.new_nodes));
  for (size_t k = 0; k + 1 < out.nodes.size(); ++k) EXPECT_NE(argmax_code(out.nodes[k].probs), 'd') << "not cut at the goal";
  ASSERT_EQ(out.edge_probs.size(), out.nodes.size() + 1);
  for (size_t i = 0; i < out.edge_probs.size(); ++i) {
    ASSERT_EQ(out.edge_probs[i].size(), i);
    for (double v : out.edge_probs[i]) EXPECT_TRUE(v >= 0.0 && v <= 1.0);
  }
  // in a room that already looks like the goal nothing is imagined
  in.goal = 'b';
  EXPECT_TRUE(p->predict(in).empty());
}

TEST(Hindsight, RoomEntriesAreJudgedByThePreviousStepsFirstImaginedNode) {
  std::vector<StepRecord> steps(5);
  const int regions[5] = {0, 0, 1, 2, 2};
  const char types[5] = {'h', 'h', 'k', 'b', 'b'};
  for (int s = 0; s < 5; ++s) {
    steps[static_cast<size_t>(s)].step = s;
    steps[static_cast<size_t>(s)].truth.region = regions[s];
    steps[static_cast<size_t>(s)].truth.type = types[s];
  }
  steps[1].prediction.nodes = {{one_hot('k'), -1}};  // entering region 1 (k): right
  steps[2].prediction.nodes = {{one_hot('d'), -1}};  // entering region 2 (b): wrong
  const auto checks = room_entry_checks(steps);
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_EQ(checks[0].step, 2);
  EXPECT_TRUE(checks[0].right());
  EXPECT_EQ(checks[1].predicted, 'd');
  EXPECT_EQ(checks[1].actual, 'b');
  EXPECT_FALSE(checks[1].right());
  EXPECT_DOUBLE_EQ(*next_room_accuracy(steps), 50.0);
  EXPECT_FALSE(room_entry_check(steps, 1).has_value());  // same region, no entry
  steps[1].prediction.nodes.clear(), steps[2].prediction.nodes.clear();
  EXPECT_FALSE(next_room_accuracy(steps).has_value());  // nothing imagined, nothing judged
}

// A type-Markov table given as --predictor FILE.json: bad ones are refused in one line naming
// the file, without nlohmann's "[json.exception…]" prefix, and counts must be numbers >= 0.
TEST(TypeMarkovTable, BadTablesAreRefusedInOneLineNamingTheFile) {
  const std::filesystem::path dir = std::filesystem::path(TOPONAV_TEST_OUTPUT) / "type_markov_bad";
  std::filesystem::create_directories(dir);
  const std::string head = R"({"format": "toponav-type-markov", "version": 1, "buildings": 1, "counts": )";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"a":)", "malformed table"},
      {"[]", "not a type-Markov table"},
      {head + R"({"h": {"k": {"l": "3"}}}})", "is not a non-negative number"},
      {head + R"({"h": {"k": {"l": -3}}}})", "is not a non-negative number"},
      {head + R"([]})", "\"counts\" is not an object"},
      {head + R"({"h": {"k": 5}}})", "is not an object"},
  };
  int i = 0;
  for (const auto& [text, expect] : cases) {
    const std::filesystem::path f = dir / ("t" + std::to_string(i++) + ".json");
    { std::ofstream(f) << text; }
    try {
      engine::load_type_markov(f);
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::exception& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(f.string() + ": ", 0), 0u) << m;
      EXPECT_NE(m.find(expect), std::string::npos) << m;
      EXPECT_EQ(m.find("json.exception"), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
  EXPECT_NO_THROW(engine::load_type_markov(std::filesystem::path(TOPONAV_SOURCE_DIR) / "resources" / "type_markov.json"));
}
