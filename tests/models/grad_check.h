#pragma once
// Central finite differences against the autodiff gradient, in float.
//
// The checked scalar is L = Σ r ⊙ f(inputs) with a fixed random r in [−1, 1] (summed in double),
// so every output element and every input element matters. With float storage the central
// difference with step h has truncation error O(h²·f''') and rounding error about
// ε_float·|terms|/h; h = 1e-2 balances both for values of order one, and the tolerance
// |analytic − numeric| ≤ kAbsTol + kRelTol·|numeric| (5e-4, 5e-3) sits about ten times above the
// largest error observed over these tests (6e-5, conv and multi-head attention), while a wrong rule
// (a dropped term, a wrong sign or factor) errs by O(0.01–1). Kinks (ReLU at 0, ties in max-pooling) are kept away from by the inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "models/autograd.h"
#include "models/init.h"
#include "models/ops.h"

namespace toponav::models::testing {

constexpr double kStep = 1e-2;
constexpr double kAbsTol = 5e-4;
constexpr double kRelTol = 5e-3;

/// A constant of the given shape, standard normal (seeded).
inline Tensor randn(Shape s, uint64_t seed, double sd = 1.0) {
  Rng rng(seed);
  Tensor t(std::move(s));
  for (auto& v : t.data) v = static_cast<float>(sd * rng.normal());
  return t;
}

/// Largest |analytic − numeric| beyond tolerance is reported; returns the worst error seen.
inline double check_gradients(const std::function<Var()>& f, const std::vector<Var>& inputs,
                              const std::string& what) {
  const Var out0 = f();
  Rng rng(99);
  std::vector<float> r(out0->value.size());
  for (auto& v : r) v = static_cast<float>(2.0 * rng.uniform() - 1.0);
  auto project = [&](const Var& out) {
    double s = 0.0;
    for (size_t i = 0; i < r.size(); ++i) s += static_cast<double>(r[i]) * out->value[i];
    return s;
  };
  for (const auto& in : inputs) in->grad = Tensor();
  backward(sum(mul(out0, constant(Tensor::from(out0->value.shape, r)))));
  double worst = 0.0;
  for (size_t k = 0; k < inputs.size(); ++k) {
    Node& in = *inputs[k];
    EXPECT_EQ(in.grad.size(), in.value.size()) << what << ": input " << k << " got no gradient";
    if (in.grad.size() != in.value.size()) continue;
    const Tensor analytic = in.grad;
    for (size_t i = 0; i < in.value.size(); ++i) {
      const float x = in.value[i];
      in.value[i] = static_cast<float>(x + kStep);
      const double up = project(f());
      in.value[i] = static_cast<float>(x - kStep);
      const double down = project(f());
      in.value[i] = x;
      const double numeric = (up - down) / (2.0 * kStep);
      const double err = std::abs(analytic[i] - numeric);
      worst = std::max(worst, err);
      EXPECT_LE(err, kAbsTol + kRelTol * std::abs(numeric))
          << what << ": input " << k << " element " << i << " analytic " << analytic[i] << " numeric " << numeric;
    }
  }
  return worst;
}

}  // namespace toponav::models::testing
