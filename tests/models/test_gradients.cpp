// Every layer and loss of models/ against central finite differences (see grad_check.h for the
// step and tolerance), plus the value checks that finite differences cannot make: focal γ = 0
// equals cross-entropy, and the mixture-of-Bernoulli NLL equals its direct sum.
#include <gtest/gtest.h>

#include <cmath>

#include "models/conv.h"
#include "models/error.h"
#include "models/layers.h"
#include "models/losses.h"
#include "tests/models/grad_check.h"

using namespace toponav::models;
using namespace toponav::models::testing;

namespace {

/// Values of magnitude in [0.2, 1.2] with random signs: no ReLU kink within the step.
Tensor away_from_zero(Shape s, uint64_t seed) {
  Rng rng(seed);
  Tensor t(std::move(s));
  for (auto& v : t.data) v = static_cast<float>((0.2 + rng.uniform()) * (rng.uniform() < 0.5 ? -1 : 1));
  return t;
}

/// A random permutation of evenly spaced values 0.1 apart: no two within a step (max-pool ties).
Tensor distinct(Shape s, uint64_t seed) {
  Tensor t(std::move(s));
  Rng rng(seed);
  for (size_t i = 0; i < t.size(); ++i) t[i] = 0.1f * static_cast<float>(i) - 0.05f * static_cast<float>(t.size());
  for (size_t i = t.size(); i > 1; --i) std::swap(t[i - 1], t[static_cast<size_t>(rng.index(static_cast<int>(i)))]);
  return t;
}

}  // namespace

TEST(ModelsGradients, ElementwiseAndMatrixOps) {
  const Var a = parameter(randn({3, 4}, 1)), b = parameter(randn({4, 5}, 2)), c = parameter(randn({3, 4}, 3));
  const Var row = parameter(randn({4}, 4));
  check_gradients([&] { return matmul(a, b); }, {a, b}, "matmul");
  check_gradients([&] { return transpose(a); }, {a}, "transpose");
  check_gradients([&] { return add_row(mul(a, c), row); }, {a, c, row}, "mul+add_row");
  check_gradients([&] { return sub(a, c); }, {a, c}, "sub");
  check_gradients([&] { return sigmoid(a); }, {a}, "sigmoid");
  check_gradients([&] { return tanh(a); }, {a}, "tanh");
  check_gradients([&] { return softmax_rows(a); }, {a}, "softmax_rows");
  check_gradients([&] { return concat_cols({slice_cols(a, 1, 2), c}); }, {a, c}, "slice+concat");
  check_gradients([&] { return mean(reshape(a, {12})); }, {a}, "reshape+mean");
  const Var r = parameter(away_from_zero({3, 4}, 5));
  check_gradients([&] { return relu(r); }, {r}, "relu");
}

TEST(ModelsGradients, LinearAndMlp) {
  Rng rng(7);
  const Linear lin(5, 3, rng);
  const Var x = parameter(randn({4, 5}, 8));
  check_gradients([&] { return lin(x); }, {x, lin.weight, lin.bias}, "linear");
  const MLP mlp({5, 6, 3}, rng);
  std::vector<Var> inputs{x};
  for (const auto& [name, v] : mlp.params()) inputs.push_back(v);
  check_gradients([&] { return mlp(x); }, inputs, "mlp");
}

TEST(ModelsGradients, Conv2d) {
  Rng rng(11);
  const Var x = parameter(randn({2, 2, 5, 6}, 12));
  const Conv2d same(2, 3, {3, 1, 1}, rng);
  check_gradients([&] { return same(x); }, {x, same.weight, same.bias}, "conv 3x3 s1 p1");
  const Conv2d strided(2, 2, {2, 2, 0}, rng);
  check_gradients([&] { return strided(x); }, {x, strided.weight, strided.bias}, "conv 2x2 s2 p0");
}

TEST(ModelsGradients, Pooling) {
  const Var x = parameter(distinct({2, 2, 4, 6}, 13));
  check_gradients([&] { return max_pool2d(x, 2, 2); }, {x}, "max_pool 2/2");
  check_gradients([&] { return max_pool2d(x, 3, 1); }, {x}, "max_pool 3/1 (overlapping)");
  check_gradients([&] { return avg_pool2d(x, 2, 2); }, {x}, "avg_pool 2/2");
  check_gradients([&] { return avg_pool2d(x, 3, 1); }, {x}, "avg_pool 3/1");
  check_gradients([&] { return global_avg_pool(x); }, {x}, "global_avg_pool");
  check_gradients([&] { return flatten(x); }, {x}, "flatten");
}

TEST(ModelsGradients, LayerNorm) {
  LayerNorm ln(5);
  ln.gain->value = randn({5}, 14);
  ln.bias->value = randn({5}, 15);
  const Var x = parameter(randn({3, 5}, 16));
  check_gradients([&] { return ln(x); }, {x, ln.gain, ln.bias}, "layer_norm");
}

TEST(ModelsGradients, LstmCellOverTwoSteps) {
  Rng rng(17);
  const LSTMCell cell(3, 4, rng);
  const Var x1 = parameter(randn({2, 3}, 18)), x2 = parameter(randn({2, 3}, 19));
  const LSTMState s0{parameter(randn({2, 4}, 20, 0.5)), parameter(randn({2, 4}, 21, 0.5))};
  std::vector<Var> inputs{x1, x2, s0.h, s0.c};
  for (const auto& [name, v] : cell.params()) inputs.push_back(v);
  check_gradients([&] {
    const LSTMState s2 = cell(x2, cell(x1, s0));
    return concat_cols({s2.h, s2.c});
  }, inputs, "lstm");
}

TEST(ModelsGradients, GruCellOverTwoSteps) {
  Rng rng(22);
  const GRUCell cell(3, 4, rng);
  const Var x1 = parameter(randn({2, 3}, 23)), x2 = parameter(randn({2, 3}, 24));
  const Var h0 = parameter(randn({2, 4}, 25, 0.5));
  std::vector<Var> inputs{x1, x2, h0};
  for (const auto& [name, v] : cell.params()) inputs.push_back(v);
  check_gradients([&] { return cell(x2, cell(x1, h0)); }, inputs, "gru");
}

TEST(ModelsGradients, Attention) {
  const Var q = parameter(randn({2, 4}, 26)), k = parameter(randn({5, 4}, 27)), v = parameter(randn({5, 3}, 28));
  check_gradients([&] { return scaled_dot_product_attention(q, k, v); }, {q, k, v}, "sdp attention");
  Rng rng(29);
  const MultiHeadAttention mha(4, 2, rng);
  const Var mem = parameter(randn({5, 4}, 30));
  std::vector<Var> inputs{q, mem};
  for (const auto& [name, p] : mha.params()) inputs.push_back(p);
  check_gradients([&] { return mha(q, mem); }, inputs, "multi-head attention");
}

TEST(ModelsGradients, ClassificationLosses) {
  const Var z = parameter(randn({4, 3}, 31, 1.5));
  const std::vector<int> y{0, 2, 1, 2};
  const std::vector<float> w{0.5f, 2.0f, 1.0f};
  check_gradients([&] { return cross_entropy(z, y); }, {z}, "cross_entropy");
  check_gradients([&] { return cross_entropy(z, y, w); }, {z}, "cross_entropy weighted");
  check_gradients([&] { return focal_loss(z, y, 0.5f); }, {z}, "focal 0.5");
  check_gradients([&] { return focal_loss(z, y, 2.0f, w); }, {z}, "focal 2 weighted");
  const Var b = parameter(randn({6}, 32, 2.0));
  const std::vector<float> t{1, 0, 1, 1, 0, 0.25f};
  check_gradients([&] { return binary_cross_entropy(b, t); }, {b}, "bce");
}

TEST(ModelsGradients, MixtureOfBernoulliNll) {
  const Var mix = parameter(randn({3}, 33));
  const Var theta = parameter(randn({5, 3}, 34, 1.5));
  const std::vector<float> y{1, 0, 0, 1, 1};
  check_gradients([&] { return mixture_bernoulli_nll(mix, theta, y); }, {mix, theta}, "mixture-of-Bernoulli NLL");
}

TEST(ModelsLosses, FocalWithGammaZeroEqualsCrossEntropy) {
  const Var z = parameter(randn({5, 4}, 35, 2.0));
  const std::vector<int> y{3, 0, 1, 1, 2};
  const std::vector<float> w{1.0f, 0.3f, 2.0f, 1.5f};
  const Var ce = cross_entropy(z, y, w);
  backward(ce);
  const Tensor g_ce = z->grad;
  z->grad = Tensor();
  const Var fl = focal_loss(z, y, 0.0f, w);
  backward(fl);
  EXPECT_NEAR(fl->value[0], ce->value[0], 1e-6);
  for (size_t i = 0; i < g_ce.size(); ++i) EXPECT_NEAR(z->grad[i], g_ce[i], 1e-7) << i;
  // And γ > 0 is a different loss: down-weighted for well-classified rows.
  EXPECT_LT(focal_loss(z, y, 2.0f, w)->value[0], ce->value[0]);
}

TEST(ModelsLosses, CrossEntropyValueByHand) {
  // logits (0, ln 3) → p = (1/4, 3/4); −log p for labels 1 and 0, weights 2 and 1.
  const Var z = constant(Tensor::from({2, 2}, {0.0f, std::log(3.0f), 0.0f, std::log(3.0f)}));
  EXPECT_NEAR(cross_entropy(z, {1, 0})->value[0], 0.5 * (std::log(4.0 / 3.0) + std::log(4.0)), 1e-6);
  EXPECT_NEAR(cross_entropy(z, {1, 0}, {1.0f, 2.0f})->value[0], (2 * std::log(4.0 / 3.0) + std::log(4.0)) / 3, 1e-6);
}

TEST(ModelsLosses, MixtureOfBernoulliEqualsDirectSum) {
  const Tensor mix = randn({2}, 36), theta = randn({3, 2}, 37);
  const std::vector<float> y{1, 0, 1};
  double alpha_norm = std::exp(mix[0]) + std::exp(mix[1]), p = 0.0;
  for (int k = 0; k < 2; ++k) {
    double prod = std::exp(mix[static_cast<size_t>(k)]) / alpha_norm;
    for (int e = 0; e < 3; ++e) {
      const double s = 1.0 / (1.0 + std::exp(-theta[static_cast<size_t>(e * 2 + k)]));
      prod *= y[static_cast<size_t>(e)] ? s : 1.0 - s;
    }
    p += prod;
  }
  EXPECT_NEAR(mixture_bernoulli_nll(constant(mix), constant(theta), y)->value[0], -std::log(p), 1e-5);
  // One component reduces it to the edges' binary cross-entropy summed over edges.
  const Tensor one = randn({3, 1}, 38);
  EXPECT_NEAR(mixture_bernoulli_nll(constant(Tensor({1})), constant(one), y)->value[0],
              3.0 * binary_cross_entropy(constant(one), y)->value[0], 1e-5);
}

TEST(ModelsLosses, SoftCrossEntropyByHandItsGradientAndOneHotTargetsAreCrossEntropy) {
  // logits (0, ln 3) → p = (1/4, 3/4); target (0.5, 0.5): −(0.5 ln ¼ + 0.5 ln ¾).
  const Var z = constant(Tensor::from({1, 2}, {0.0f, std::log(3.0f)}));
  EXPECT_NEAR(soft_cross_entropy(z, Tensor::from({1, 2}, {0.5f, 0.5f}))->value[0], -0.5 * (std::log(0.25) + std::log(0.75)), 1e-6);
  const Var w = parameter(randn({4, 3}, 38, 1.5));
  const Tensor t = Tensor::from({4, 3}, {0.2f, 0.3f, 0.5f, 1, 0, 0, 0, 0.6f, 0.4f, 0.1f, 0.1f, 0.8f});
  check_gradients([&] { return soft_cross_entropy(w, t); }, {w}, "soft cross-entropy");
  const std::vector<int> y{0, 2, 1, 2};
  Tensor one_hot({4, 3});
  for (int i = 0; i < 4; ++i) one_hot.mat()(i, y[static_cast<size_t>(i)]) = 1.0f;
  w->grad = Tensor();  // the check above leaves its gradients
  const Var hard = cross_entropy(w, y);
  backward(hard);
  const Tensor g = w->grad;
  w->grad = Tensor();
  const Var soft = soft_cross_entropy(w, one_hot);
  backward(soft);
  EXPECT_NEAR(soft->value[0], hard->value[0], 1e-6);
  for (size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(w->grad[i], g[i], 1e-7) << i;
  EXPECT_THROW(soft_cross_entropy(w, Tensor({4, 2})), Error);
}
