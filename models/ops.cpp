#include "models/ops.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "models/parallel.h"

namespace toponav::models {
namespace {

int rows_of(const Tensor& t) { return static_cast<int>(t.mat().rows()); }
int cols_of(const Tensor& t) { return static_cast<int>(t.mat().cols()); }

/// Calls body(i) for every i in [0, n): in chunks over the threads when n is large (message
/// passing makes tensors of a million entries), in one loop when small. Each i is written by one
/// thread only, so the result is the same for any thread count.
template <class F>
void elementwise(size_t n, F body) {
  constexpr size_t kChunk = 1 << 15;
  if (n < 2 * kChunk) {
    for (size_t i = 0; i < n; ++i) body(i);
    return;
  }
  const int chunks = static_cast<int>((n + kChunk - 1) / kChunk);
  parallel_for(chunks, [&](int c) {
    const size_t end = std::min(n, (static_cast<size_t>(c) + 1) * kChunk);
    for (size_t i = static_cast<size_t>(c) * kChunk; i < end; ++i) body(i);
  });
}

/// Elementwise unary op whose derivative is a function of the input x and output y.
template <class F, class D>
Var unary(const Var& a, F f, D dfdx) {
  Tensor y(a->value.shape);
  float* out = y.data.data();
  const float* in = a->value.data.data();
  elementwise(y.size(), [&](size_t i) { out[i] = f(in[i]); });
  return make_node(std::move(y), {a}, [dfdx](Node& self) {
    Node& x = *self.parents[0];
    if (!x.requires_grad) return;
    float* g = x.grad_buffer().data.data();
    const float *gy = self.grad.data.data(), *xv = x.value.data.data(), *yv = self.value.data.data();
    elementwise(self.value.size(), [&](size_t i) { g[i] += gy[i] * dfdx(xv[i], yv[i]); });
  });
}

}  // namespace

Var matmul(const Var& a, const Var& b) {
  assert(cols_of(a->value) == rows_of(b->value));
  Tensor y({rows_of(a->value), cols_of(b->value)});
  y.mat().noalias() = a->value.mat() * b->value.mat();
  return make_node(std::move(y), {a, b}, [](Node& self) {
    Node& A = *self.parents[0];
    Node& B = *self.parents[1];
    const auto g = self.grad.mat();
    if (A.requires_grad) A.grad_buffer().mat().noalias() += g * B.value.mat().transpose();
    if (B.requires_grad) B.grad_buffer().mat().noalias() += A.value.mat().transpose() * g;
  });
}

Var transpose(const Var& a) {
  Tensor y({cols_of(a->value), rows_of(a->value)});
  y.mat() = a->value.mat().transpose();
  return make_node(std::move(y), {a}, [](Node& self) {
    Node& A = *self.parents[0];
    A.grad_buffer().mat() += self.grad.mat().transpose();
  });
}

Var add(const Var& a, const Var& b) {
  assert(a->value.size() == b->value.size());
  Tensor y = a->value;
  {
    float* out = y.data.data();
    const float* bv = b->value.data.data();
    elementwise(y.size(), [&](size_t i) { out[i] += bv[i]; });
  }
  return make_node(std::move(y), {a, b}, [](Node& self) {
    for (auto& p : self.parents)
      if (p->requires_grad) {
        float* g = p->grad_buffer().data.data();
        const float* gy = self.grad.data.data();
        elementwise(self.grad.size(), [&](size_t i) { g[i] += gy[i]; });
      }
  });
}

Var sub(const Var& a, const Var& b) { return add(a, scale(b, -1.0f)); }

Var mul(const Var& a, const Var& b) {
  assert(a->value.size() == b->value.size());
  Tensor y = a->value;
  {
    float* out = y.data.data();
    const float* bv = b->value.data.data();
    elementwise(y.size(), [&](size_t i) { out[i] *= bv[i]; });
  }
  return make_node(std::move(y), {a, b}, [](Node& self) {
    Node& A = *self.parents[0];
    Node& B = *self.parents[1];
    const float* gy = self.grad.data.data();
    if (A.requires_grad) {
      float* g = A.grad_buffer().data.data();
      const float* bv = B.value.data.data();
      elementwise(self.grad.size(), [&](size_t i) { g[i] += gy[i] * bv[i]; });
    }
    if (B.requires_grad) {
      float* g = B.grad_buffer().data.data();
      const float* av = A.value.data.data();
      elementwise(self.grad.size(), [&](size_t i) { g[i] += gy[i] * av[i]; });
    }
  });
}

Var add_row(const Var& a, const Var& row) {
  assert(static_cast<size_t>(cols_of(a->value)) == row->value.size());
  Tensor y = a->value;
  y.mat().rowwise() += row->value.mat(1, static_cast<int>(row->value.size())).row(0);
  return make_node(std::move(y), {a, row}, [](Node& self) {
    Node& A = *self.parents[0];
    Node& R = *self.parents[1];
    if (A.requires_grad) A.grad_buffer().mat() += self.grad.mat();
    if (R.requires_grad) R.grad_buffer().mat(1, static_cast<int>(R.value.size())) += self.grad.mat().colwise().sum();
  });
}

Var scale(const Var& a, float s) {
  return unary(a, [s](float x) { return s * x; }, [s](float, float) { return s; });
}

Var one_minus(const Var& a) {
  return unary(a, [](float x) { return 1.0f - x; }, [](float, float) { return -1.0f; });
}

Var relu(const Var& a) {
  return unary(a, [](float x) { return x > 0.0f ? x : 0.0f; }, [](float x, float) { return x > 0.0f ? 1.0f : 0.0f; });
}

Var sigmoid(const Var& a) {
  return unary(a, [](float x) { return 1.0f / (1.0f + std::exp(-x)); }, [](float, float y) { return y * (1.0f - y); });
}

Var tanh(const Var& a) {
  return unary(a, [](float x) { return std::tanh(x); }, [](float, float y) { return 1.0f - y * y; });
}

Var softmax_rows(const Var& a) {
  Tensor y = a->value;
  auto m = y.mat();
  for (int r = 0; r < m.rows(); ++r) {
    m.row(r).array() -= m.row(r).maxCoeff();
    m.row(r) = m.row(r).array().exp().matrix();
    m.row(r) /= m.row(r).sum();
  }
  return make_node(std::move(y), {a}, [](Node& self) {
    const auto s = self.value.mat();
    const auto g = self.grad.mat();
    auto ga = self.parents[0]->grad_buffer().mat();
    for (int r = 0; r < s.rows(); ++r) {
      const float dot = s.row(r).dot(g.row(r));
      ga.row(r).array() += s.row(r).array() * (g.row(r).array() - dot);
    }
  });
}

Var slice_cols(const Var& a, int begin, int count) {
  const int rows = rows_of(a->value);
  assert(begin >= 0 && begin + count <= cols_of(a->value));
  Tensor y({rows, count});
  y.mat() = a->value.mat().middleCols(begin, count);
  return make_node(std::move(y), {a}, [begin, count](Node& self) {
    self.parents[0]->grad_buffer().mat().middleCols(begin, count) += self.grad.mat();
  });
}

Var slice_rows(const Var& a, int begin, int count) {
  const int cols = cols_of(a->value);
  assert(begin >= 0 && begin + count <= rows_of(a->value));
  Tensor y({count, cols});
  y.mat() = a->value.mat().middleRows(begin, count);
  return make_node(std::move(y), {a}, [begin, count](Node& self) {
    self.parents[0]->grad_buffer().mat().middleRows(begin, count) += self.grad.mat();
  });
}

Var concat_cols(const std::vector<Var>& parts) {
  const int rows = rows_of(parts.at(0)->value);
  int cols = 0;
  for (const auto& p : parts) {
    assert(rows_of(p->value) == rows);
    cols += cols_of(p->value);
  }
  Tensor y({rows, cols});
  int at = 0;
  for (const auto& p : parts) {
    const int c = cols_of(p->value);
    y.mat().middleCols(at, c) = p->value.mat();
    at += c;
  }
  return make_node(std::move(y), parts, [](Node& self) {
    int at = 0;
    for (auto& p : self.parents) {
      const int c = cols_of(p->value);
      if (p->requires_grad) p->grad_buffer().mat() += self.grad.mat().middleCols(at, c);
      at += c;
    }
  });
}

Var reshape(const Var& a, Shape shape) {
  assert(numel(shape) == a->value.size());
  Tensor y = Tensor::from(std::move(shape), a->value.data);
  return make_node(std::move(y), {a}, [](Node& self) {
    Tensor& g = self.parents[0]->grad_buffer();
    for (size_t i = 0; i < g.size(); ++i) g[i] += self.grad[i];
  });
}

Var sum(const Var& a) {
  double s = 0.0;
  for (float v : a->value.data) s += v;
  return make_node(Tensor::from({1}, {static_cast<float>(s)}), {a}, [](Node& self) {
    Tensor& g = self.parents[0]->grad_buffer();
    for (size_t i = 0; i < g.size(); ++i) g[i] += self.grad[0];
  });
}

Var mean(const Var& a) { return scale(sum(a), 1.0f / static_cast<float>(a->value.size())); }

Var gather_rows(const Var& a, std::vector<int> idx) {
  const int cols = cols_of(a->value), rows = rows_of(a->value);
  Tensor y({static_cast<int>(idx.size()), cols});
  auto Y = y.mat();
  const auto A = a->value.mat();
  for (size_t k = 0; k < idx.size(); ++k) {
    assert(idx[k] >= 0 && idx[k] < rows);
    Y.row(static_cast<int>(k)) = A.row(idx[k]);
  }
  (void)rows;
  return make_node(std::move(y), {a}, [idx = std::move(idx)](Node& self) {
    auto G = self.parents[0]->grad_buffer().mat();
    const auto g = self.grad.mat();
    for (size_t k = 0; k < idx.size(); ++k) G.row(idx[k]) += g.row(static_cast<int>(k));
  });
}

Var scatter_add_rows(const Var& a, std::vector<int> idx, int rows) {
  const int cols = cols_of(a->value);
  assert(static_cast<size_t>(rows_of(a->value)) == idx.size());
  Tensor y({rows, cols});
  auto Y = y.mat();
  const auto A = a->value.mat();
  for (size_t k = 0; k < idx.size(); ++k) {
    assert(idx[k] >= 0 && idx[k] < rows);
    Y.row(idx[k]) += A.row(static_cast<int>(k));
  }
  return make_node(std::move(y), {a}, [idx = std::move(idx)](Node& self) {
    auto G = self.parents[0]->grad_buffer().mat();
    const auto g = self.grad.mat();
    for (size_t k = 0; k < idx.size(); ++k) G.row(static_cast<int>(k)) += g.row(idx[k]);
  });
}

Var linear_blocked(const Var& x, const Var& weight, const Var& bias) {
  const int M = rows_of(x->value), K = cols_of(x->value), N = cols_of(weight->value);
  assert(rows_of(weight->value) == K && bias->value.size() == static_cast<size_t>(N));
  const int blocks = (M + kLinearBlockRows - 1) / kLinearBlockRows;
  Tensor y({M, N});
  {
    const auto X = x->value.mat();
    const auto W = weight->value.mat();
    const auto b = bias->value.mat(1, N);
    auto Y = y.mat();
    parallel_for(blocks, [&](int k) {
      const int r0 = k * kLinearBlockRows, n = std::min(kLinearBlockRows, M - r0);
      Y.middleRows(r0, n).noalias() = X.middleRows(r0, n) * W;
      Y.middleRows(r0, n).rowwise() += b.row(0);
    });
  }
  return make_node(std::move(y), {x, weight, bias}, [M, K, N, blocks](Node& self) {
    Node& X = *self.parents[0];
    Node& W = *self.parents[1];
    Node& B = *self.parents[2];
    const auto g = self.grad.mat();
    if (X.requires_grad) {
      auto dX = X.grad_buffer().mat();
      const auto Wv = W.value.mat();
      parallel_for(blocks, [&](int k) {
        const int r0 = k * kLinearBlockRows, n = std::min(kLinearBlockRows, M - r0);
        dX.middleRows(r0, n).noalias() += g.middleRows(r0, n) * Wv.transpose();
      });
    }
    if (W.requires_grad) {
      std::vector<Matrix> part(static_cast<size_t>(blocks));
      const auto Xv = X.value.mat();
      parallel_for(blocks, [&](int k) {
        const int r0 = k * kLinearBlockRows, n = std::min(kLinearBlockRows, M - r0);
        part[static_cast<size_t>(k)].noalias() = Xv.middleRows(r0, n).transpose() * g.middleRows(r0, n);
      });
      auto dW = W.grad_buffer().mat(K, N);
      for (const Matrix& p : part) dW += p;
    }
    if (B.requires_grad) B.grad_buffer().mat(1, N) += g.colwise().sum();
  });
}

}  // namespace toponav::models
