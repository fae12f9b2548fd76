// Batch normalisation: gradients in both modes, per-channel statistics in training, running
// estimates, and evaluation that does not depend on the rest of the batch.
#include <gtest/gtest.h>

#include <cmath>

#include "models/batch_norm.h"
#include "tests/models/grad_check.h"

using namespace toponav::models;
using namespace toponav::models::testing;

TEST(ModelsBatchNorm, GradientsInTrainingAndEvaluation) {
  BatchNorm bn(3);
  bn.gain->value = randn({3}, 1);
  bn.bias->value = randn({3}, 2);
  const Var img = parameter(randn({4, 3, 2, 2}, 3));
  check_gradients([&] { return bn.train(img); }, {img, bn.gain, bn.bias}, "batch_norm train [N,C,H,W]");
  const Var feat = parameter(randn({5, 3}, 4));
  check_gradients([&] { return bn.train(feat); }, {feat, bn.gain, bn.bias}, "batch_norm train [N,C]");
  bn.running_mean->value = randn({3}, 5);
  bn.running_var->value = Tensor::from({3}, {0.5f, 1.5f, 2.0f});
  check_gradients([&] { return bn.eval(img); }, {img, bn.gain, bn.bias}, "batch_norm eval");
}

TEST(ModelsBatchNorm, TrainingNormalisesEachChannelAndTracksRunningStatistics) {
  BatchNorm bn(2);
  Tensor x = randn({6, 2, 3, 3}, 6);
  for (size_t i = 0; i < x.size(); ++i) x[i] = x[i] * 3.0f + ((i / 9) % 2 ? 5.0f : -2.0f);  // channel 1 shifted
  const Tensor y = bn.train(constant(x))->value;
  for (int c = 0; c < 2; ++c) {
    double s = 0, ss = 0, xs = 0, xss = 0;
    for (int n = 0; n < 6; ++n)
      for (int i = 0; i < 9; ++i) {
        const size_t k = static_cast<size_t>((n * 2 + c) * 9 + i);
        s += y[k], ss += y[k] * y[k], xs += x[k], xss += x[k] * x[k];
      }
    EXPECT_NEAR(s / 54, 0.0, 1e-5);
    EXPECT_NEAR(ss / 54, 1.0, 1e-3);
    // After one step from (0, 1) the running estimates moved 10 % of the way.
    const double mean = xs / 54, unbiased = (xss - 54 * mean * mean) / 53;
    EXPECT_NEAR(bn.running_mean->value[static_cast<size_t>(c)], 0.1 * mean, 1e-4);
    EXPECT_NEAR(bn.running_var->value[static_cast<size_t>(c)], 0.9 + 0.1 * unbiased, 1e-3);
  }
}

TEST(ModelsBatchNorm, EvaluationIsPerSample) {
  BatchNorm bn(2);
  const Tensor batch = randn({4, 2}, 7, 2.0);
  for (int i = 0; i < 50; ++i) bn.train(constant(batch));
  const Tensor all = bn.eval(constant(batch))->value;
  const Tensor first = bn.eval(constant(Tensor::from({1, 2}, {batch[0], batch[1]})))->value;
  EXPECT_FLOAT_EQ(first[0], all[0]);
  EXPECT_FLOAT_EQ(first[1], all[1]);
  // Training mode normalises by the batch instead: a lone sample would come out as zero.
  EXPECT_NE(bn.train(constant(batch))->value[0], bn.train(constant(Tensor::from({1, 2}, {batch[0], batch[1]})))->value[0]);
}
