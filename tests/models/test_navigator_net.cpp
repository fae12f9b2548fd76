// The navigator network (models/navigator_net.h): gradients of a two-step episode loss against
// finite differences, the weight file's round trip, and one-line errors for bad rows and files.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "models/error.h"
#include "models/navigator_net.h"
#include "models/weights_io.h"
#include "tests/models/grad_check.h"

using namespace toponav::models;
namespace fs = std::filesystem;

namespace {

NavigatorConfig tiny(bool graph = true) {
  NavigatorConfig c;
  c.classes = 3;
  c.node_dim = 4;
  c.candidate_dim = 5;
  c.current_dim = 2;
  c.previous_dim = 3;
  c.hidden = 6;
  c.model_dim = 4;
  c.heads = 2;
  c.graph = graph;
  return c;
}

NavigatorStep step_of(int nodes, int candidates, uint64_t seed) {
  NavigatorStep s;
  s.destination = 1;
  s.nodes = toponav::models::testing::randn({nodes, 4}, seed);
  s.candidates = toponav::models::testing::randn({candidates, 5}, seed + 1);
  s.current = toponav::models::testing::randn({2}, seed + 2).data;
  s.previous = toponav::models::testing::randn({3}, seed + 3).data;
  return s;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(TOPONAV_TEST_OUTPUT) / "navigator_net" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(NavigatorNet, EpisodeLossGradientsMatchFiniteDifferences) {
  for (bool graph : {true, false}) {
    SCOPED_TRACE(graph ? "graph" : "baseline");
    Rng rng(3);
    const NavigatorNet net(tiny(graph), rng);
    const std::vector<NavigatorStep> steps = {step_of(3, 4, 10), step_of(2, 2, 20)};
    auto f = [&] {
      LSTMState s = net.initial(steps[0].destination);
      std::vector<Var> logits;
      for (const NavigatorStep& x : steps) logits.push_back(net.step(x, s));
      return episode_loss(logits, {2, 0});
    };
    toponav::models::testing::check_gradients(f, values_of(net.trainable()), "navigator");
  }
}

TEST(NavigatorNet, ScoresEveryCandidateAndTheFileRoundTrips) {
  const fs::path d = scratch("roundtrip");
  Rng rng(5);
  const NavigatorNet net(tiny(), rng);
  net.save(d / "nav.tnw");
  const NavigatorNet back = NavigatorNet::load(d / "nav.tnw");
  EXPECT_TRUE(back.config().graph);
  LSTMState a = net.initial(1), b = back.initial(1);
  for (int k = 0; k < 3; ++k) {
    const NavigatorStep s = step_of(k, 3 + k, 40 + static_cast<uint64_t>(k));
    const Var la = net.step(s, a), lb = back.step(s, b);
    ASSERT_EQ(la->value.shape, (Shape{1, 3 + k}));
    EXPECT_EQ(la->value.data, lb->value.data);
  }
  // the Baseline stores no graph encoder and ignores nodes
  Rng r2(5);
  const NavigatorNet base(tiny(false), r2);
  base.save(d / "base.tnw");
  EXPECT_FALSE(NavigatorNet::load(d / "base.tnw").config().graph);
  LSTMState s1 = base.initial(0), s2 = base.initial(0);
  NavigatorStep with = step_of(4, 3, 60), without = with;
  without.nodes = Tensor({0, 4});
  EXPECT_EQ(base.step(with, s1)->value.data, base.step(without, s2)->value.data);
}

TEST(NavigatorNet, BadRowsAndBadFilesAreOneLineErrors) {
  const fs::path d = scratch("errors");
  Rng rng(0);
  const NavigatorNet net(tiny(), rng);
  LSTMState s = net.initial(0);
  EXPECT_THROW(net.initial(3), Error);  // not a class
  NavigatorStep wrong = step_of(2, 2, 1);
  wrong.candidates = Tensor({2, 4});
  EXPECT_THROW(net.step(wrong, s), Error);
  NavigatorStep none = step_of(2, 2, 1);
  none.candidates = Tensor({0, 5});
  EXPECT_THROW(net.step(none, s), Error);
  NavigatorStep nan = step_of(2, 2, 1);
  nan.current[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(net.step(nan, s), Error);
  NavigatorConfig odd = tiny();
  odd.heads = 3;  // 4 is not divisible by 3
  EXPECT_THROW(NavigatorNet(odd, rng), Error);
  // another model's file
  save_weights(d / "other.tnw", {{"meta", constant(Tensor::from({2}, {7.0f, 1.0f}))}});
  try {
    NavigatorNet::load(d / "other.tnw");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "other.tnw").string()), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  // a NaN weight
  NamedParams p = net.all_params();
  p[1].second->value.data[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(save_weights(d / "nan.tnw", p), Error);  // never written (weights_io refuses non-finite values)
  EXPECT_FALSE(std::filesystem::exists(d / "nan.tnw"));
  p[1].second->value.data[0] = 0.0f;
  // a meta asking for a huge network is refused from the stored shapes, before building it
  NamedParams huge = net.all_params();
  huge[0].second = constant(Tensor::from({11}, {2.0f, 3.0f, 4.0f, 5.0f, 2.0f, 3.0f, 100000.0f, 4.0f, 2.0f, 1.0f, 0.0f}));
  save_weights(d / "huge.tnw", huge);
  EXPECT_THROW(NavigatorNet::load(d / "huge.tnw"), Error);
}

TEST(NavigatorNet, AnUntrainedResidualNetScoresAsItsPriorAndLearnsAGain) {
  NavigatorConfig c = tiny();
  c.residual = true;
  Rng rng(9);
  const NavigatorNet net(c, rng);
  NavigatorStep s = step_of(2, 3, 70);
  s.prior = {0.5f, -1.0f, 2.0f};
  LSTMState st = net.initial(1);
  EXPECT_EQ(net.step(s, st)->value.data, s.prior);  // W5 starts at zero, the gain at one
  NavigatorStep missing = s;
  missing.prior.pop_back();
  EXPECT_THROW(net.step(missing, st), Error);
  // gradients of the gain and of every other weight
  const std::vector<NavigatorStep> steps = {s, [&] {
                                               NavigatorStep t = step_of(1, 2, 80);
                                               t.prior = {1.0f, 0.0f};
                                               return t;
                                             }()};
  auto f = [&] {
    LSTMState x = net.initial(1);
    std::vector<Var> logits;
    for (const NavigatorStep& in : steps) logits.push_back(net.step(in, x));
    return episode_loss(logits, {1, 0});
  };
  toponav::models::testing::check_gradients(f, values_of(net.trainable()), "residual navigator");
  const fs::path d = scratch("residual");
  net.save(d / "r.tnw");
  EXPECT_TRUE(NavigatorNet::load(d / "r.tnw").config().residual);
}

TEST(NavigatorNet, VersionOneFilesStillLoad) {
  const fs::path d = scratch("v1");
  Rng rng(2);
  const NavigatorNet net(tiny(), rng);
  NamedParams p = net.all_params();
  ASSERT_EQ(p[0].first, "meta");
  std::vector<float> m = p[0].second->value.data;
  ASSERT_EQ(m.size(), 11u);
  m.pop_back();
  m[0] = 1.0f;  // the layout before `residual`
  p[0].second = constant(Tensor::from({10}, m));
  save_weights(d / "v1.tnw", p);
  const NavigatorNet back = NavigatorNet::load(d / "v1.tnw");
  EXPECT_FALSE(back.config().residual);
  LSTMState a = net.initial(2), b = back.initial(2);
  const NavigatorStep s = step_of(2, 3, 90);
  EXPECT_EQ(net.step(s, a)->value.data, back.step(s, b)->value.data);
}
