#pragma once
/// @file
/// @brief Layers on [N, D] feature batches: Linear, MLP, LayerNorm, LSTM and GRU cells, attention.
///
/// A layer owns its parameters (Vars) and lists them by name with `params()`; a model appends
/// its layers' lists under prefixes (models/autograd.h `append`) for the optimiser and weight file.
#include <vector>

#include "models/autograd.h"
#include "models/init.h"

namespace toponav::models {

/// @brief y = x W + b, W [in, out].
struct Linear {
  Var weight, bias;
  Linear(int in, int out, Rng& rng, Init init = Init::kHe);
  Var operator()(const Var& x) const;
  NamedParams params() const { return {{"weight", weight}, {"bias", bias}}; }
};

/// @brief Linear layers with ReLU between them (none after the last): sizes {in, h1, ..., out}.
struct MLP {
  std::vector<Linear> layers;
  MLP(const std::vector<int>& sizes, Rng& rng);
  Var operator()(const Var& x) const;
  NamedParams params() const;
};

/// Input standardisation from training rows [N, D]: per column the mean and 1 / sample standard
/// deviation (at least 1e-4; 1 for fewer than two rows), written into `mean` and `inv_std` [D].
void column_standardisation(const Tensor& rows, std::vector<float>& mean, std::vector<float>& inv_std);

/// Layer normalisation of each row of [M, D], then per-feature gain [D] and bias [D].
Var layer_norm(const Var& x, const Var& gain, const Var& bias, float eps = 1e-5f);

/// @brief Layer normalisation over the last dimension (same in training and inference).
struct LayerNorm {
  Var gain, bias;
  float eps = 1e-5f;
  explicit LayerNorm(int features);
  Var operator()(const Var& x) const { return layer_norm(x, gain, bias, eps); }
  NamedParams params() const { return {{"gain", gain}, {"bias", bias}}; }
};

/// @brief Hidden and cell state of an LSTM, each [N, hidden].
struct LSTMState {
  Var h, c;
};

/// @brief LSTM cell: gates i, f, g, o from x W_x + h W_h + b (forget-gate bias starts at 1).
struct LSTMCell {
  int hidden;
  Linear input, recurrent;  //!< [in, 4·hidden] and [hidden, 4·hidden], each with a bias
  LSTMCell(int in, int hidden, Rng& rng);
  LSTMState zero_state(int batch) const;
  LSTMState operator()(const Var& x, const LSTMState& s) const;
  NamedParams params() const;
};

/// @brief GRU cell: r, z gates and candidate n; h' = (1 − z) ⊙ n + z ⊙ h.
struct GRUCell {
  int hidden;
  Linear input, recurrent;  //!< [in, 3·hidden] and [hidden, 3·hidden], each with a bias
  GRUCell(int in, int hidden, Rng& rng);
  Var zero_state(int batch) const;
  Var operator()(const Var& x, const Var& h) const;
  NamedParams params() const;
};

/// softmax(q kᵀ / √d) v for q [Nq, d], k [Nk, d], v [Nk, dv] → [Nq, dv].
Var scaled_dot_product_attention(const Var& q, const Var& k, const Var& v);

/// @brief Multi-head attention: per-head projections of queries, keys, values, then an output
/// projection. `model_dim` must be divisible by `heads`.
struct MultiHeadAttention {
  int heads;
  Linear wq, wk, wv, wo;
  MultiHeadAttention(int model_dim, int heads, Rng& rng);
  /// queries [Nq, model_dim], memory [Nk, model_dim] → [Nq, model_dim].
  Var operator()(const Var& queries, const Var& memory) const;
  NamedParams params() const;
};

}  // namespace toponav::models
