#include "models/layers.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "models/ops.h"

namespace toponav::models {

Linear::Linear(int in, int out, Rng& rng, Init init)
    : weight(parameter(init_tensor({in, out}, in, out, init, rng))), bias(parameter(Tensor({out}))) {}

Var Linear::operator()(const Var& x) const { return add_row(matmul(x, weight), bias); }

MLP::MLP(const std::vector<int>& sizes, Rng& rng) {
  assert(sizes.size() >= 2);
  for (size_t i = 0; i + 1 < sizes.size(); ++i)
    layers.emplace_back(sizes[i], sizes[i + 1], rng, i + 2 == sizes.size() ? Init::kXavier : Init::kHe);
}

Var MLP::operator()(const Var& x) const {
  Var h = x;
  for (size_t i = 0; i < layers.size(); ++i) {
    h = layers[i](h);
    if (i + 1 < layers.size()) h = relu(h);
  }
  return h;
}

NamedParams MLP::params() const {
  NamedParams out;
  for (size_t i = 0; i < layers.size(); ++i) append(out, "fc" + std::to_string(i) + ".", layers[i].params());
  return out;
}

Var layer_norm(const Var& x, const Var& gain, const Var& bias, float eps) {
  const auto X = x->value.mat();
  const int rows = static_cast<int>(X.rows()), cols = static_cast<int>(X.cols());
  assert(gain->value.size() == static_cast<size_t>(cols) && bias->value.size() == static_cast<size_t>(cols));
  Tensor xhat(x->value.shape), y(x->value.shape);
  Eigen::VectorXf inv_sd(rows);
  const auto g = gain->value.mat(1, cols), b = bias->value.mat(1, cols);
  for (int r = 0; r < rows; ++r) {
    const float mu = X.row(r).mean();
    const float var = (X.row(r).array() - mu).square().mean();
    inv_sd[r] = 1.0f / std::sqrt(var + eps);
    xhat.mat().row(r) = (X.row(r).array() - mu) * inv_sd[r];
    y.mat().row(r) = xhat.mat().row(r).cwiseProduct(g) + b;
  }
  return make_node(std::move(y), {x, gain, bias}, [xhat = std::move(xhat), inv_sd, rows, cols](Node& self) {
    Node& X = *self.parents[0];
    Node& G = *self.parents[1];
    Node& B = *self.parents[2];
    const auto dy = self.grad.mat();
    const auto xh = xhat.mat();
    if (G.requires_grad) G.grad_buffer().mat(1, cols) += dy.cwiseProduct(xh).colwise().sum();
    if (B.requires_grad) B.grad_buffer().mat(1, cols) += dy.colwise().sum();
    if (!X.requires_grad) return;
    auto dx = X.grad_buffer().mat();
    const auto g = G.value.mat(1, cols);
    for (int r = 0; r < rows; ++r) {
      const Eigen::RowVectorXf dxh = dy.row(r).cwiseProduct(g);
      const float m1 = dxh.mean(), m2 = dxh.cwiseProduct(xh.row(r)).mean();
      dx.row(r) += inv_sd[r] * (dxh.array() - m1 - xh.row(r).array() * m2).matrix();
    }
  });
}

LayerNorm::LayerNorm(int features) : gain(parameter(Tensor({features}, 1.0f))), bias(parameter(Tensor({features}))) {}

LSTMCell::LSTMCell(int in, int h, Rng& rng)
    : hidden(h), input(in, 4 * h, rng, Init::kXavier), recurrent(h, 4 * h, rng, Init::kXavier) {
  // The forget gate starts open, so early gradients pass through the cell state.
  for (int j = h; j < 2 * h; ++j) input.bias->value[static_cast<size_t>(j)] = 1.0f;
}

LSTMState LSTMCell::zero_state(int batch) const {
  return {constant(Tensor({batch, hidden})), constant(Tensor({batch, hidden}))};
}

LSTMState LSTMCell::operator()(const Var& x, const LSTMState& s) const {
  const Var z = add(input(x), recurrent(s.h));
  const Var i = sigmoid(slice_cols(z, 0, hidden));
  const Var f = sigmoid(slice_cols(z, hidden, hidden));
  const Var g = tanh(slice_cols(z, 2 * hidden, hidden));
  const Var o = sigmoid(slice_cols(z, 3 * hidden, hidden));
  const Var c = add(mul(f, s.c), mul(i, g));
  return {mul(o, tanh(c)), c};
}

NamedParams LSTMCell::params() const {
  NamedParams out;
  append(out, "input.", input.params());
  append(out, "recurrent.", recurrent.params());
  return out;
}

GRUCell::GRUCell(int in, int h, Rng& rng)
    : hidden(h), input(in, 3 * h, rng, Init::kXavier), recurrent(h, 3 * h, rng, Init::kXavier) {}

Var GRUCell::zero_state(int batch) const { return constant(Tensor({batch, hidden})); }

Var GRUCell::operator()(const Var& x, const Var& h) const {
  const Var a = input(x), b = recurrent(h);
  const Var r = sigmoid(add(slice_cols(a, 0, hidden), slice_cols(b, 0, hidden)));
  const Var z = sigmoid(add(slice_cols(a, hidden, hidden), slice_cols(b, hidden, hidden)));
  const Var n = tanh(add(slice_cols(a, 2 * hidden, hidden), mul(r, slice_cols(b, 2 * hidden, hidden))));
  return add(mul(one_minus(z), n), mul(z, h));
}

NamedParams GRUCell::params() const {
  NamedParams out;
  append(out, "input.", input.params());
  append(out, "recurrent.", recurrent.params());
  return out;
}

Var scaled_dot_product_attention(const Var& q, const Var& k, const Var& v) {
  const float s = 1.0f / std::sqrt(static_cast<float>(q->value.dim(-1)));
  return matmul(softmax_rows(scale(matmul(q, transpose(k)), s)), v);
}

MultiHeadAttention::MultiHeadAttention(int d, int h, Rng& rng)
    : heads(h), wq(d, d, rng, Init::kXavier), wk(d, d, rng, Init::kXavier), wv(d, d, rng, Init::kXavier),
      wo(d, d, rng, Init::kXavier) {
  assert(d % h == 0);
}

Var MultiHeadAttention::operator()(const Var& queries, const Var& memory) const {
  const Var q = wq(queries), k = wk(memory), v = wv(memory);
  const int dh = q->value.dim(-1) / heads;
  std::vector<Var> outs;
  for (int i = 0; i < heads; ++i)
    outs.push_back(scaled_dot_product_attention(slice_cols(q, i * dh, dh), slice_cols(k, i * dh, dh),
                                                slice_cols(v, i * dh, dh)));
  return wo(concat_cols(outs));
}

NamedParams MultiHeadAttention::params() const {
  NamedParams out;
  append(out, "q.", wq.params());
  append(out, "k.", wk.params());
  append(out, "v.", wv.params());
  append(out, "o.", wo.params());
  return out;
}

void column_standardisation(const Tensor& rows, std::vector<float>& mean, std::vector<float>& inv_std) {
  const auto f = rows.mat();
  const int d = static_cast<int>(f.cols());
  mean.assign(static_cast<size_t>(d), 0.0f);
  inv_std.assign(static_cast<size_t>(d), 1.0f);
  for (int j = 0; j < d; ++j) {
    double s = 0.0, s2 = 0.0;
    for (int i = 0; i < f.rows(); ++i) s += f(i, j);
    const double m = f.rows() ? s / static_cast<double>(f.rows()) : 0.0;
    for (int i = 0; i < f.rows(); ++i) s2 += (f(i, j) - m) * (f(i, j) - m);
    const double sd = f.rows() > 1 ? std::sqrt(s2 / static_cast<double>(f.rows() - 1)) : 1.0;
    mean[static_cast<size_t>(j)] = static_cast<float>(m);
    inv_std[static_cast<size_t>(j)] = static_cast<float>(1.0 / std::max(sd, 1e-4));
  }
}

}  // namespace toponav::models
