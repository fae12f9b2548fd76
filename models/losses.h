#pragma once
/// @file
/// @brief Losses, each returning a scalar [1] Var: cross-entropy, focal, binary cross-entropy,
/// and the mixture-of-Bernoulli negative log-likelihood of GRAN-style edge generation.
#include <vector>

#include "models/autograd.h"

namespace toponav::models {

/// Mean of −log softmax(logits)[label] over the rows of logits [N, C]. With class weights
/// ([C], optional) each row counts w[label] and the sum is divided by Σ w[label] (PyTorch's rule).
Var cross_entropy(const Var& logits, const std::vector<int>& labels, const std::vector<float>& class_weights = {});

/// Focal loss −(1 − p)^γ log p with p = softmax(logits)[label], averaged as cross_entropy;
/// γ = 0 gives cross-entropy.
Var focal_loss(const Var& logits, const std::vector<int>& labels, float gamma,
               const std::vector<float>& class_weights = {});

/// Mean binary cross-entropy of sigmoid(logits) against targets in [0, 1] (same element count).
/// Mean over the rows of −Σ_c t_c log softmax(logits)_c, targets [N, C] with rows summing to 1
/// (a soft label); the gradient is softmax − t. @throws Error on a shape mismatch.
Var soft_cross_entropy(const Var& logits, const Tensor& targets);

Var binary_cross_entropy(const Var& logits, const std::vector<float>& targets);

/// −log Σ_k α_k Π_e θ_{k,e}^{y_e} (1 − θ_{k,e})^{1 − y_e} for one graph's new edges, with
/// α = softmax(mixture_logits [K]) and θ = sigmoid(edge_logits [E, K]); labels y ∈ {0, 1}, [E].
/// The paper's edge model (Prediction, after GRAN); evaluated with log-sum-exp.
Var mixture_bernoulli_nll(const Var& mixture_logits, const Var& edge_logits, const std::vector<float>& labels);

}  // namespace toponav::models
