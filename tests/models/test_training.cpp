// Tiny training runs: an MLP and a CNN learn separable synthetic problems (loss falls, accuracy
// far above chance), and training is bitwise reproducible from a seed whatever the thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "models/conv.h"
#include "models/layers.h"
#include "models/losses.h"
#include "models/ops.h"
#include "models/optim.h"
#include "models/parallel.h"

using namespace toponav::models;

namespace {

/// Three Gaussian blobs in 2-D (centres on a circle of radius 2, sd 0.5): nearly separable.
void blobs(int n, uint64_t seed, Tensor& x, std::vector<int>& y) {
  Rng rng(seed);
  x = Tensor({n, 2});
  y.assign(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    const int c = i % 3;
    const double a = 2.0 * M_PI * c / 3.0;
    x.mat()(i, 0) = static_cast<float>(2.0 * std::cos(a) + 0.5 * rng.normal());
    x.mat()(i, 1) = static_cast<float>(2.0 * std::sin(a) + 0.5 * rng.normal());
    y[static_cast<size_t>(i)] = c;
  }
}

/// 8×8 one-channel images holding a bright horizontal (class 0) or vertical (class 1) bar at a
/// random place, plus noise: needs a spatial filter, not a pixel sum.
void bars(int n, uint64_t seed, Tensor& x, std::vector<int>& y) {
  Rng rng(seed);
  x = Tensor({n, 1, 8, 8});
  y.assign(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    const int c = i % 2, at = rng.index(8), from = rng.index(4);
    float* img = x.data.data() + static_cast<size_t>(i) * 64;
    for (int p = 0; p < 64; ++p) img[p] = static_cast<float>(0.3 * rng.normal());
    for (int t = from; t < from + 4; ++t) img[c == 0 ? at * 8 + t : t * 8 + at] += 1.0f;
    y[static_cast<size_t>(i)] = c;
  }
}

double accuracy(const Tensor& logits, const std::vector<int>& y) {
  int right = 0;
  const auto m = logits.mat();
  for (int i = 0; i < m.rows(); ++i) {
    Eigen::Index arg;
    m.row(i).maxCoeff(&arg);
    right += static_cast<int>(arg) == y[static_cast<size_t>(i)];
  }
  return static_cast<double>(right) / static_cast<double>(m.rows());
}

/// A small CNN: conv 3×3 → ReLU → max-pool 2 → conv 3×3 → ReLU → global average → linear.
struct TinyCnn {
  Conv2d c1, c2;
  Linear head;
  explicit TinyCnn(Rng& rng) : c1(1, 6, {3, 1, 1}, rng), c2(6, 8, {3, 1, 1}, rng), head(8, 2, rng, Init::kXavier) {}
  Var operator()(const Var& x) const { return head(global_avg_pool(relu(c2(max_pool2d(relu(c1(x)), 2, 2))))); }
  NamedParams params() const {
    NamedParams p;
    append(p, "c1.", c1.params());
    append(p, "c2.", c2.params());
    append(p, "head.", head.params());
    return p;
  }
};

/// Trains TinyCnn for `steps` full-batch Adam steps; returns its weights, flattened.
std::vector<float> train_cnn(uint64_t seed, int threads, int steps) {
  set_num_threads(threads);
  Rng rng(seed);
  const TinyCnn net(rng);
  Tensor x;
  std::vector<int> y;
  bars(16, seed + 1, x, y);
  Adam opt(values_of(net.params()), {.lr = 1e-2f, .weight_decay = 1e-3f});
  for (int s = 0; s < steps; ++s) {
    opt.zero_grad();
    backward(focal_loss(net(constant(x)), y, 0.5f));
    opt.step();
  }
  set_num_threads(0);
  std::vector<float> w;
  for (const auto& [name, v] : net.params()) w.insert(w.end(), v->value.data.begin(), v->value.data.end());
  return w;
}

}  // namespace

TEST(ModelsTraining, MlpLearnsBlobs) {
  Rng rng(1);
  const MLP mlp({2, 16, 16, 3}, rng);
  Tensor x, xt;
  std::vector<int> y, yt;
  blobs(150, 2, x, y);
  blobs(150, 3, xt, yt);
  Adam opt(values_of(mlp.params()), {.lr = 1e-2f});
  const double before = cross_entropy(mlp(constant(x)), y)->value[0];
  double loss = before;
  for (int step = 0; step < 150; ++step) {
    opt.zero_grad();
    const Var l = cross_entropy(mlp(constant(x)), y);
    loss = l->value[0];
    backward(l);
    opt.step();
  }
  EXPECT_LT(loss, 0.5 * before);
  EXPECT_GT(accuracy(mlp(constant(xt))->value, yt), 0.9);  // chance is 1/3
}

TEST(ModelsTraining, CnnLearnsBarOrientation) {
  Rng rng(4);
  const TinyCnn net(rng);
  Tensor x, xt;
  std::vector<int> y, yt;
  bars(64, 5, x, y);
  bars(64, 6, xt, yt);
  Adam opt(values_of(net.params()), {.lr = 1e-2f});
  const double before = cross_entropy(net(constant(x)), y)->value[0];
  double loss = before;
  for (int step = 0; step < 60; ++step) {
    opt.zero_grad();
    const Var l = focal_loss(net(constant(x)), y, 0.5f);
    loss = cross_entropy(net(constant(x)), y)->value[0];
    backward(l);
    opt.step();
  }
  EXPECT_LT(loss, 0.5 * before);
  EXPECT_GT(accuracy(net(constant(xt))->value, yt), 0.85);  // chance is 1/2
}

TEST(ModelsTraining, SameSeedSameWeightsAnyThreadCount) {
  const auto one = train_cnn(7, 1, 4);
  const auto two = train_cnn(7, 2, 4);
  const auto again = train_cnn(7, 2, 4);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(float))) << "1 vs 2 threads";
  EXPECT_EQ(0, std::memcmp(two.data(), again.data(), two.size() * sizeof(float))) << "rerun";
  const auto other = train_cnn(8, 2, 4);
  EXPECT_NE(one, other) << "a different seed must give different weights";
  EXPECT_NE(one, train_cnn(7, 1, 0)) << "the steps must change the weights";
}

TEST(ModelsTraining, AdamWeightDecayShrinksWithoutGradient) {
  const Var w = parameter(Tensor::from({2}, {1.0f, -2.0f}));
  Adam opt({w}, {.lr = 0.1f, .weight_decay = 0.5f});
  w->grad = Tensor({2});  // a zero gradient: only the decay acts
  opt.step();
  EXPECT_FLOAT_EQ(w->value[0], 1.0f * (1 - 0.1f * 0.5f));
  EXPECT_FLOAT_EQ(w->value[1], -2.0f * (1 - 0.1f * 0.5f));
}

TEST(ModelsTraining, AdamStepAtAGivenRateMovesByThatRate) {
  // Adam's first step moves each weight by lr · sign(g) (m̂ / √v̂ = ±1, eps aside); weight decay
  // scales with the step size given, as AdamW's does under a schedule.
  const Var w = parameter(Tensor::from({2}, {1.0f, -2.0f}));
  Adam opt({w}, {.lr = 0.1f, .weight_decay = 0.5f});
  w->grad = Tensor::from({2}, {3.0f, -0.5f});
  opt.step(0.01f);
  EXPECT_NEAR(w->value[0], 1.0f - 0.01f - 0.01f * 0.5f * 1.0f, 1e-6f);
  EXPECT_NEAR(w->value[1], -2.0f + 0.01f - 0.01f * 0.5f * -2.0f, 1e-6f);
  // step() is step(config lr), to the bit
  const Var a = parameter(Tensor::from({1}, {0.7f})), b = parameter(Tensor::from({1}, {0.7f}));
  Adam oa({a}, {.lr = 0.03f}), ob({b}, {.lr = 0.03f});
  for (int i = 0; i < 3; ++i) {
    a->grad = Tensor::from({1}, {0.2f + static_cast<float>(i)});
    b->grad = a->grad;
    oa.step();
    ob.step(0.03f);
  }
  EXPECT_EQ(a->value[0], b->value[0]);
}

TEST(ModelsTraining, InitialisationIsSeededAndScaled) {
  Rng a(3), b(3), c(4);
  const Tensor ta = init_tensor({256, 64}, 256, 64, Init::kHe, a);
  EXPECT_EQ(ta.data, init_tensor({256, 64}, 256, 64, Init::kHe, b).data);
  EXPECT_NE(ta.data, init_tensor({256, 64}, 256, 64, Init::kHe, c).data);
  double ss = 0.0;
  for (float v : ta.data) ss += static_cast<double>(v) * v;
  EXPECT_NEAR(std::sqrt(ss / static_cast<double>(ta.size())), std::sqrt(2.0 / 256), 0.01 * std::sqrt(2.0 / 256) * 5);
  const Tensor tx = init_tensor({100, 50}, 100, 50, Init::kXavier, a);
  const float bound = static_cast<float>(std::sqrt(6.0 / 150));
  for (float v : tx.data) ASSERT_LE(std::abs(v), bound);
}
