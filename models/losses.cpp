#include "models/losses.h"

#include <cassert>
#include <cmath>

#include "models/error.h"

namespace toponav::models {
namespace {

/// Row-wise softmax of [N, C] in double.
Eigen::MatrixXd softmax(const Tensor& logits) {
  Eigen::MatrixXd p = logits.mat().cast<double>();
  for (int r = 0; r < p.rows(); ++r) {
    p.row(r).array() -= p.row(r).maxCoeff();
    p.row(r) = p.row(r).array().exp().matrix();
    p.row(r) /= p.row(r).sum();
  }
  return p;
}

std::vector<double> row_weights(const std::vector<int>& labels, const std::vector<float>& class_weights, int classes,
                                double& total) {
  std::vector<double> w(labels.size(), 1.0);
  total = 0.0;
  for (size_t n = 0; n < labels.size(); ++n) {
    assert(labels[n] >= 0 && labels[n] < classes);
    if (!class_weights.empty()) w[n] = class_weights.at(static_cast<size_t>(labels[n]));
    total += w[n];
  }
  return w;
}

double log_sigmoid(double z) { return z >= 0 ? -std::log1p(std::exp(-z)) : z - std::log1p(std::exp(z)); }

}  // namespace

Var cross_entropy(const Var& logits, const std::vector<int>& labels, const std::vector<float>& class_weights) {
  const Eigen::MatrixXd p = softmax(logits->value);
  assert(static_cast<size_t>(p.rows()) == labels.size());
  double total = 0.0;
  const auto w = row_weights(labels, class_weights, static_cast<int>(p.cols()), total);
  double loss = 0.0;
  for (size_t n = 0; n < labels.size(); ++n) loss -= w[n] * std::log(p(static_cast<int>(n), labels[n]));
  return make_node(Tensor::from({1}, {static_cast<float>(loss / total)}), {logits},
                   [p, labels, w, total](Node& self) {
                     // d/dz of −log p_y is p − onehot(y).
                     auto g = self.parents[0]->grad_buffer().mat();
                     for (int n = 0; n < p.rows(); ++n) {
                       const double k = self.grad[0] * w[static_cast<size_t>(n)] / total;
                       for (int c = 0; c < p.cols(); ++c)
                         g(n, c) += static_cast<float>(k * (p(n, c) - (c == labels[static_cast<size_t>(n)])));
                     }
                   });
}

Var soft_cross_entropy(const Var& logits, const Tensor& targets) {
  const Eigen::MatrixXd p = softmax(logits->value);
  if (targets.rank() != 2 || targets.dim(0) != p.rows() || targets.dim(1) != p.cols())
    throw Error("soft cross-entropy", "targets are " + shape_string(targets.shape) + " for logits " + shape_string(logits->value.shape));
  const int n = static_cast<int>(p.rows()), c = static_cast<int>(p.cols());
  double loss = 0.0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < c; ++k) {
      const double t = targets.data[static_cast<size_t>(i) * c + k];
      if (t > 0.0) loss -= t * std::log(p(i, k));
    }
  return make_node(Tensor::from({1}, {static_cast<float>(loss / n)}), {logits}, [p, targets, n, c](Node& self) {
    auto g = self.parents[0]->grad_buffer().mat();
    const double k = self.grad[0] / n;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < c; ++j) g(i, j) += static_cast<float>(k * (p(i, j) - targets.data[static_cast<size_t>(i) * c + j]));
  });
}

Var focal_loss(const Var& logits, const std::vector<int>& labels, float gamma, const std::vector<float>& class_weights) {
  const Eigen::MatrixXd p = softmax(logits->value);
  double total = 0.0;
  const auto w = row_weights(labels, class_weights, static_cast<int>(p.cols()), total);
  double loss = 0.0;
  for (size_t n = 0; n < labels.size(); ++n) {
    const double pt = p(static_cast<int>(n), labels[n]);
    loss -= w[n] * std::pow(1.0 - pt, gamma) * std::log(pt);
  }
  return make_node(Tensor::from({1}, {static_cast<float>(loss / total)}), {logits},
                   [p, labels, w, total, gamma](Node& self) {
                     // L = −(1 − p_t)^γ log p_t and dp_t/dz_c = p_t (δ_cy − p_c), so
                     // dL/dz_c = [γ (1 − p_t)^(γ−1) p_t log p_t − (1 − p_t)^γ] (δ_cy − p_c).
                     auto g = self.parents[0]->grad_buffer().mat();
                     for (int n = 0; n < p.rows(); ++n) {
                       const int y = labels[static_cast<size_t>(n)];
                       const double pt = p(n, y), q = 1.0 - pt;
                       const double first = (gamma == 0.0f || q <= 0.0) ? 0.0 : gamma * std::pow(q, gamma - 1.0) * pt * std::log(pt);
                       const double factor = (first - std::pow(q, gamma)) * self.grad[0] * w[static_cast<size_t>(n)] / total;
                       for (int c = 0; c < p.cols(); ++c) g(n, c) += static_cast<float>(factor * ((c == y) - p(n, c)));
                     }
                   });
}

Var binary_cross_entropy(const Var& logits, const std::vector<float>& targets) {
  assert(logits->value.size() == targets.size());
  const size_t n = targets.size();
  double loss = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double z = logits->value[i], t = targets[i];
    loss -= t * log_sigmoid(z) + (1.0 - t) * log_sigmoid(-z);
  }
  return make_node(Tensor::from({1}, {static_cast<float>(loss / static_cast<double>(n))}), {logits},
                   [targets, n](Node& self) {
                     Tensor& g = self.parents[0]->grad_buffer();
                     const double k = self.grad[0] / static_cast<double>(n);
                     for (size_t i = 0; i < n; ++i) {
                       const double s = 1.0 / (1.0 + std::exp(-static_cast<double>(self.parents[0]->value[i])));
                       g[i] += static_cast<float>(k * (s - targets[i]));
                     }
                   });
}

Var mixture_bernoulli_nll(const Var& mixture_logits, const Var& edge_logits, const std::vector<float>& labels) {
  const int K = static_cast<int>(mixture_logits->value.size());
  const auto theta = edge_logits->value.mat(static_cast<int>(labels.size()), K);
  const int E = static_cast<int>(labels.size());
  // ℓ_k = log α_k + Σ_e log Bernoulli(y_e; θ_ke); loss = −logsumexp_k ℓ_k.
  Eigen::VectorXd a = mixture_logits->value.mat(K, 1).cast<double>();
  a.array() -= a.maxCoeff();
  const double lse_a = std::log(a.array().exp().sum());
  Eigen::VectorXd ell = a.array() - lse_a;
  const Eigen::VectorXd log_alpha = ell;
  for (int e = 0; e < E; ++e)
    for (int k = 0; k < K; ++k) {
      const double z = theta(e, k), y = labels[static_cast<size_t>(e)];
      ell[k] += y * log_sigmoid(z) + (1.0 - y) * log_sigmoid(-z);
    }
  const double top = ell.maxCoeff();
  const double lse = top + std::log((ell.array() - top).exp().sum());
  // Responsibilities r_k = softmax(ℓ)_k: dL/dmix_k = α_k − r_k, dL/dθ_ek = −r_k (y_e − σ(θ_ek)).
  const Eigen::VectorXd r = (ell.array() - lse).exp();
  const Eigen::VectorXd alpha = log_alpha.array().exp();
  return make_node(Tensor::from({1}, {static_cast<float>(-lse)}), {mixture_logits, edge_logits},
                   [r, alpha, labels, K, E](Node& self) {
                     const double up = self.grad[0];
                     Node& M = *self.parents[0];
                     Node& T = *self.parents[1];
                     if (M.requires_grad) {
                       Tensor& g = M.grad_buffer();
                       for (int k = 0; k < K; ++k) g[static_cast<size_t>(k)] += static_cast<float>(up * (alpha[k] - r[k]));
                     }
                     if (T.requires_grad) {
                       auto g = T.grad_buffer().mat(E, K);
                       const auto th = T.value.mat(E, K);
                       for (int e = 0; e < E; ++e)
                         for (int k = 0; k < K; ++k) {
                           const double s = 1.0 / (1.0 + std::exp(-static_cast<double>(th(e, k))));
                           g(e, k) += static_cast<float>(-up * r[k] * (labels[static_cast<size_t>(e)] - s));
                         }
                     }
                   });
}

}  // namespace toponav::models
