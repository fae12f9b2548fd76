// The CGGN's pieces (models/cggn.h): gather/scatter/blocked-linear gradients, the whole network's
// gradient, the mixture-of-Bernoulli loss and edge sampling against hand-computed values, a weight
// file round trip and its refusals, and thread-count independence of a training step.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "models/cggn.h"
#include "models/error.h"
#include "models/losses.h"
#include "models/ops.h"
#include "models/optim.h"
#include "models/parallel.h"
#include "models/weights_io.h"
#include "tests/models/grad_check.h"

namespace toponav::models {
namespace {
using testing::check_gradients;
using testing::randn;
namespace fs = std::filesystem;

CggnConfig tiny_config() {
  CggnConfig c;
  c.classes = 3, c.max_nodes = 3, c.new_nodes = 2, c.hidden = 3, c.layers = 2, c.mixtures = 2, c.node_hidden = 3;
  return c;
}

CggnGraph tiny_graph() {
  CggnGraph g;
  g.observed = 2;
  g.edges = {{0, 1}};
  g.features = {0.7f, 0.2f, 0.1f, 0.0f, 1.0f, 0.0f};
  g.current = 1;
  g.destination = 2;
  return g;
}

CggnTarget tiny_target() {
  CggnTarget t;
  t.classes = {0, 2};
  t.links = {{1}, {0, 2}};  // new node 0 links to the current room; new node 1 to room 0 and new node 0
  return t;
}

TEST(Cggn, GatherScatterAndBlockedLinearGradients) {
  const Var a = parameter(randn({4, 3}, 1));
  check_gradients([&] { return gather_rows(a, {2, 0, 2, 3}); }, {a}, "gather_rows");
  check_gradients([&] { return scatter_add_rows(a, {1, 1, 0, 4}, 5); }, {a}, "scatter_add_rows");
  check_gradients([&] { return slice_rows(a, 1, 2); }, {a}, "slice_rows");
  // more rows than one block, so the block sums of the weight gradient are exercised
  const Var x = parameter(randn({kLinearBlockRows + 44, 3}, 2)), w = parameter(randn({3, 2}, 3)), b = parameter(randn({2}, 4));
  check_gradients([&] { return linear_blocked(x, w, b); }, {x, w, b}, "linear_blocked");
  // and it computes x W + b
  const Var y = linear_blocked(x, w, b), ref = add_row(matmul(x, w), b);
  for (size_t i = 0; i < y->value.size(); ++i) EXPECT_NEAR(y->value[i], ref->value[i], 1e-5);
}

TEST(Cggn, GradientThroughTheWholeNetwork) {
  Rng rng(2);  // a seed whose ReLU pre-activations all lie farther than the finite-difference step from 0
  const Cggn net(tiny_config(), rng);
  const CggnGraph g = tiny_graph();
  const CggnTarget t = tiny_target();
  const std::vector<const CggnGraph*> gs{&g};
  const std::vector<const CggnTarget*> ts{&t};
  check_gradients([&] { return net.loss(net.forward(gs), gs, ts); }, values_of(net.trainable()), "cggn loss");
}

TEST(Cggn, MixtureOfBernoulliByHand) {
  // α = softmax(0, ln 3) = (1/4, 3/4); θ_0 = (0.5, 0.5), θ_1 = (0.8, 0.1); y = (1, 0):
  // p = 1/4 · 0.5 · 0.5 + 3/4 · 0.8 · 0.9 = 0.6025
  auto logit = [](double p) { return static_cast<float>(std::log(p / (1 - p))); };
  const Tensor mix = Tensor::from({2}, {0.0f, static_cast<float>(std::log(3.0))});
  const Tensor theta = Tensor::from({2, 2}, {logit(0.5), logit(0.8), logit(0.5), logit(0.1)});
  EXPECT_NEAR(mixture_bernoulli_nll(constant(mix), constant(theta), {1, 0})->value[0], -std::log(0.6025), 1e-5);

  CggnPrediction p;
  p.alpha = {0.25f, 0.75f};
  p.pairs = {{0, 0}, {0, 1}};
  p.theta = {{0.5f, 0.8f}, {0.5f, 0.1f}};
  EXPECT_NEAR(p.edge_probability(0), 0.725, 1e-6);
  EXPECT_NEAR(p.edge_probability(1), 0.2, 1e-6);
  Rng rng(7);
  const int n = 20000;
  int e0 = 0, e1 = 0, joint = 0;
  for (int i = 0; i < n; ++i) {
    const auto e = p.sample_edges(rng);
    e0 += e[0], e1 += e[1], joint += e[0] && !e[1];
  }
  // binomial standard deviations are ≤ 0.0035: 0.012 is over three
  EXPECT_NEAR(e0 / double(n), 0.725, 0.012);
  EXPECT_NEAR(e1 / double(n), 0.2, 0.012);
  EXPECT_NEAR(joint / double(n), 0.6025, 0.012);  // the components' correlation, not independent edges (0.58)
}

TEST(Cggn, PredictionShapesAndDistributions) {
  Rng rng(8);
  const Cggn net(tiny_config(), rng);
  const CggnPrediction p = net.predict(tiny_graph());
  ASSERT_EQ(p.node_probs.size(), 2u);
  for (const auto& row : p.node_probs) {
    double s = 0;
    for (float v : row) s += v;
    EXPECT_NEAR(s, 1.0, 1e-5);
  }
  EXPECT_EQ(p.pairs.size(), 2u + 3u);  // new node 0 with 2 observed, new node 1 with 2 observed + node 0
  double s = 0;
  for (float a : p.alpha) s += a;
  EXPECT_NEAR(s, 1.0, 1e-5);
  CggnGraph bad = tiny_graph();
  bad.observed = 4;  // more than max_nodes
  EXPECT_THROW(net.predict(bad), Error);
  bad = tiny_graph();
  bad.features[0] = std::nanf("");
  EXPECT_THROW(net.predict(bad), Error);
}

TEST(Cggn, InferenceWithoutATapeIsTheTrainingForward) {
  CggnConfig c = tiny_config();
  c.hidden = 16, c.max_nodes = 12, c.new_nodes = 3, c.mixtures = 4;
  Rng rng(12);
  const Cggn net(c, rng);
  CggnGraph g;
  g.observed = 9;
  for (int i = 1; i < 9; ++i) g.edges.emplace_back(rng.index(i), i);
  for (int i = 0; i < 9 * c.classes; ++i) g.features.push_back(static_cast<float>(rng.uniform()));
  g.current = 4, g.destination = 1;
  const CggnBatchOutput t = net.forward({&g});
  const Cggn::Logits f = net.infer(g);
  auto expect_same = [](const Tensor& a, const Matrix& b, const char* what) {
    ASSERT_EQ(a.size(), static_cast<size_t>(b.size())) << what;
    for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b.data()[i], 1e-4) << what << " " << i;
  };
  expect_same(t.node_logits->value, f.nodes, "node logits");
  expect_same(t.edge_logits->value, f.edges, "edge logits");
  expect_same(t.mixture_logits->value, f.mixture, "mixture logits");
}

TEST(Cggn, WeightFileRoundTripAndRefusals) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "cggn";
  fs::create_directories(dir);
  Rng rng(9);
  const Cggn net(tiny_config(), rng);
  net.save(dir / "p.tnw");
  const Cggn back = Cggn::load(dir / "p.tnw");
  EXPECT_EQ(back.config().hidden, 3);
  EXPECT_EQ(back.config().new_nodes, 2);
  const auto a = net.predict(tiny_graph()), b = back.predict(tiny_graph());
  EXPECT_EQ(a.node_probs, b.node_probs);
  EXPECT_EQ(a.theta, b.theta);
  // truncated, and not a predictor at all
  {
    std::ifstream in(dir / "p.tnw", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir / "cut.tnw", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  try {
    Cggn::load(dir / "cut.tnw");
    FAIL() << "a truncated file loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.tnw"), std::string::npos) << e.what();
  }
  // a config far larger than the tensors it comes with: refused before a network is built
  {
    NamedTensors t = read_weights(dir / "p.tnw");
    ASSERT_EQ(t.front().first, "config.cggn");
    t.front().second[3] = 50000;  // hidden
    NamedParams as_params;
    for (auto& [name, v] : t) as_params.emplace_back(name, constant(v));
    save_weights(dir / "big.tnw", as_params);
    try {
      Cggn::load(dir / "big.tnw");
      FAIL() << "a config that does not match its tensors loaded";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("do not match"), std::string::npos) << e.what();
    }
  }
  Rng r2(1);
  const Linear other(2, 2, r2);
  save_weights(dir / "other.tnw", other.params());
  try {
    Cggn::load(dir / "other.tnw");
    FAIL() << "a file without config.cggn loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a graph predictor"), std::string::npos) << e.what();
  }
}

TEST(Cggn, ParallelForRethrowsTheLowestIndexException) {
  set_num_threads(2);
  try {
    parallel_for(64, [](int i) {
      if (i % 7 == 3) throw Error("item", std::to_string(i));
    });
    FAIL() << "nothing thrown";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "item: 3");
  }
  set_num_threads(0);
}

TEST(Cggn, TrainingStepsAreTheSameBytesForOneAndTwoThreads) {
  auto train = [](int threads) {
    set_num_threads(threads);
    CggnConfig c = tiny_config();
    c.hidden = 8, c.layers = 2;
    Rng rng(11);
    Cggn net(c, rng);
    Adam adam(values_of(net.trainable()));
    // enough graphs for several linear blocks of edges
    std::vector<CggnGraph> graphs(60, tiny_graph());
    std::vector<CggnTarget> targets(60, tiny_target());
    for (size_t i = 0; i < graphs.size(); ++i) graphs[i].destination = static_cast<int>(i % 3);
    std::vector<const CggnGraph*> gs;
    std::vector<const CggnTarget*> ts;
    for (size_t i = 0; i < graphs.size(); ++i) gs.push_back(&graphs[i]), ts.push_back(&targets[i]);
    for (int step = 0; step < 3; ++step) {
      adam.zero_grad();
      backward(net.loss(net.forward(gs), gs, ts));
      adam.step();
    }
    std::vector<float> all;
    for (const auto& [name, v] : net.trainable()) all.insert(all.end(), v->value.data.begin(), v->value.data.end());
    set_num_threads(0);
    return all;
  };
  EXPECT_EQ(train(1), train(2));
}

}  // namespace
}  // namespace toponav::models
