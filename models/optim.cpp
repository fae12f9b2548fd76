#include "models/optim.h"

#include <cmath>

namespace toponav::models {

Adam::Adam(std::vector<Var> params, AdamConfig config) : params_(std::move(params)), config_(config) {
  for (const auto& p : params_) {
    m_.emplace_back(p->value.size(), 0.0f);
    v_.emplace_back(p->value.size(), 0.0f);
  }
}

void Adam::step(float lr) {
  ++t_;
  const double c1 = 1.0 - std::pow(static_cast<double>(config_.beta1), t_);
  const double c2 = 1.0 - std::pow(static_cast<double>(config_.beta2), t_);
  const float step = static_cast<float>(lr * std::sqrt(c2) / c1);
  for (size_t i = 0; i < params_.size(); ++i) {
    Node& p = *params_[i];
    if (p.grad.size() != p.value.size()) continue;
    auto& m = m_[i];
    auto& v = v_[i];
    for (size_t j = 0; j < p.value.size(); ++j) {
      const float g = p.grad[j];
      m[j] = config_.beta1 * m[j] + (1.0f - config_.beta1) * g;
      v[j] = config_.beta2 * v[j] + (1.0f - config_.beta2) * g * g;
      p.value[j] -= step * m[j] / (std::sqrt(v[j]) + config_.eps) + lr * config_.weight_decay * p.value[j];
    }
  }
}

}  // namespace toponav::models
