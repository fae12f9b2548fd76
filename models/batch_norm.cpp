#include "models/batch_norm.h"

#include <cassert>
#include <cmath>
#include <vector>

namespace toponav::models {
namespace {

/// Index ranges of channel c in a tensor [N, C, S...]: for each n, S contiguous values.
struct Layout {
  int n, c;
  size_t s;
  size_t at(int sample, int channel) const { return (static_cast<size_t>(sample) * c + channel) * s; }
};

Layout layout_of(const Tensor& x) {
  assert(x.rank() >= 2);
  return {x.dim(0), x.dim(1), x.size() / (static_cast<size_t>(x.dim(0)) * x.dim(1))};
}

/// y = x̂·gain + bias per channel, with x̂ = (x − mean)·inv_sd.
Tensor normalise(const Tensor& x, const Layout& L, const std::vector<double>& mean, const std::vector<double>& inv_sd,
                 const Tensor& gain, const Tensor& bias, Tensor* xhat) {
  Tensor y(x.shape);
  if (xhat) *xhat = Tensor(x.shape);
  for (int n = 0; n < L.n; ++n)
    for (int c = 0; c < L.c; ++c)
      for (size_t i = L.at(n, c), e = i + L.s; i < e; ++i) {
        const float h = static_cast<float>((x[i] - mean[static_cast<size_t>(c)]) * inv_sd[static_cast<size_t>(c)]);
        if (xhat) (*xhat)[i] = h;
        y[i] = h * gain[static_cast<size_t>(c)] + bias[static_cast<size_t>(c)];
      }
  return y;
}

}  // namespace

BatchNorm::BatchNorm(int channels)
    : gain(parameter(Tensor({channels}, 1.0f))), bias(parameter(Tensor({channels}))),
      running_mean(constant(Tensor({channels}))), running_var(constant(Tensor({channels}, 1.0f))) {}

Var BatchNorm::train(const Var& x) {
  const Layout L = layout_of(x->value);
  assert(static_cast<size_t>(L.c) == gain->value.size());
  const double m = static_cast<double>(L.n) * static_cast<double>(L.s);
  std::vector<double> mean(static_cast<size_t>(L.c), 0.0), inv_sd(static_cast<size_t>(L.c));
  for (int c = 0; c < L.c; ++c) {
    double s = 0.0, ss = 0.0;
    for (int n = 0; n < L.n; ++n)
      for (size_t i = L.at(n, c), e = i + L.s; i < e; ++i) s += x->value[i];
    const double mu = s / m;
    for (int n = 0; n < L.n; ++n)
      for (size_t i = L.at(n, c), e = i + L.s; i < e; ++i) ss += (x->value[i] - mu) * (x->value[i] - mu);
    const double var = ss / m;
    const auto k = static_cast<size_t>(c);
    mean[k] = mu;
    inv_sd[k] = 1.0 / std::sqrt(var + eps);
    const double unbiased = m > 1 ? ss / (m - 1) : var;
    running_mean->value[k] = static_cast<float>((1 - momentum) * running_mean->value[k] + momentum * mu);
    running_var->value[k] = static_cast<float>((1 - momentum) * running_var->value[k] + momentum * unbiased);
  }
  Tensor xhat;
  Tensor y = normalise(x->value, L, mean, inv_sd, gain->value, bias->value, &xhat);
  return make_node(std::move(y), {x, gain, bias}, [L, m, inv_sd, xhat = std::move(xhat)](Node& self) {
    Node& X = *self.parents[0];
    Node& G = *self.parents[1];
    Node& B = *self.parents[2];
    for (int c = 0; c < L.c; ++c) {
      const auto k = static_cast<size_t>(c);
      const float g = G.value[k];
      double sum_dy = 0.0, sum_dy_xhat = 0.0;
      for (int n = 0; n < L.n; ++n)
        for (size_t i = L.at(n, c), e = i + L.s; i < e; ++i) {
          sum_dy += self.grad[i];
          sum_dy_xhat += static_cast<double>(self.grad[i]) * xhat[i];
        }
      if (G.requires_grad) G.grad_buffer()[k] += static_cast<float>(sum_dy_xhat);
      if (B.requires_grad) B.grad_buffer()[k] += static_cast<float>(sum_dy);
      if (!X.requires_grad) continue;
      // With d x̂ = g·dy: dx = inv_sd·(d x̂ − mean(d x̂) − x̂·mean(d x̂ ⊙ x̂)).
      const double m1 = g * sum_dy / m, m2 = g * sum_dy_xhat / m;
      Tensor& dx = X.grad_buffer();
      for (int n = 0; n < L.n; ++n)
        for (size_t i = L.at(n, c), e = i + L.s; i < e; ++i)
          dx[i] += static_cast<float>(inv_sd[k] * (g * self.grad[i] - m1 - xhat[i] * m2));
    }
  });
}

Var BatchNorm::eval(const Var& x) const {
  const Layout L = layout_of(x->value);
  std::vector<double> mean(static_cast<size_t>(L.c)), inv_sd(static_cast<size_t>(L.c));
  for (size_t k = 0; k < mean.size(); ++k) {
    mean[k] = running_mean->value[k];
    inv_sd[k] = 1.0 / std::sqrt(static_cast<double>(running_var->value[k]) + eps);
  }
  Tensor xhat;
  Tensor y = normalise(x->value, L, mean, inv_sd, gain->value, bias->value, &xhat);
  return make_node(std::move(y), {x, gain, bias}, [L, inv_sd, xhat = std::move(xhat)](Node& self) {
    Node& X = *self.parents[0];
    Node& G = *self.parents[1];
    Node& B = *self.parents[2];
    for (int n = 0; n < L.n; ++n)
      for (int c = 0; c < L.c; ++c) {
        const auto k = static_cast<size_t>(c);
        for (size_t i = L.at(n, c), e = i + L.s; i < e; ++i) {
          if (G.requires_grad) G.grad_buffer()[k] += self.grad[i] * xhat[i];
          if (B.requires_grad) B.grad_buffer()[k] += self.grad[i];
          if (X.requires_grad) X.grad_buffer()[i] += static_cast<float>(self.grad[i] * G.value[k] * inv_sd[k]);
        }
      }
  });
}

NamedParams BatchNorm::params() const {
  return {{"gain", gain}, {"bias", bias}, {"running_mean", running_mean}, {"running_var", running_var}};
}

}  // namespace toponav::models
