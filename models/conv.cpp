#include "models/conv.h"

#include <cassert>
#include <limits>
#include <memory>

#include "models/ops.h"
#include "models/parallel.h"

namespace toponav::models {
namespace {

struct Dims {
  int n, c, h, w;
};
Dims dims_of(const Tensor& t) {
  assert(t.rank() == 4);
  return {t.dim(0), t.dim(1), t.dim(2), t.dim(3)};
}

/// Column matrix [C·k·k, H'·W'] of one image [C, H, W]; padding reads as zero.
void im2col(const float* img, int c, int h, int w, Window win, int ho, int wo, Matrix& col) {
  col.resize(c * win.kernel * win.kernel, ho * wo);
  for (int ch = 0; ch < c; ++ch)
    for (int ky = 0; ky < win.kernel; ++ky)
      for (int kx = 0; kx < win.kernel; ++kx) {
        float* row = col.row((ch * win.kernel + ky) * win.kernel + kx).data();
        for (int oy = 0; oy < ho; ++oy) {
          const int y = oy * win.stride - win.padding + ky;
          for (int ox = 0; ox < wo; ++ox) {
            const int x = ox * win.stride - win.padding + kx;
            const bool inside = y >= 0 && y < h && x >= 0 && x < w;
            row[oy * wo + ox] = inside ? img[(ch * h + y) * w + x] : 0.0f;
          }
        }
      }
}

/// Adds a column-matrix gradient back onto the image gradient it was gathered from.
void col2im(const Matrix& col, int c, int h, int w, Window win, int ho, int wo, float* img) {
  for (int ch = 0; ch < c; ++ch)
    for (int ky = 0; ky < win.kernel; ++ky)
      for (int kx = 0; kx < win.kernel; ++kx) {
        const float* row = col.row((ch * win.kernel + ky) * win.kernel + kx).data();
        for (int oy = 0; oy < ho; ++oy) {
          const int y = oy * win.stride - win.padding + ky;
          if (y < 0 || y >= h) continue;
          for (int ox = 0; ox < wo; ++ox) {
            const int x = ox * win.stride - win.padding + kx;
            if (x >= 0 && x < w) img[(ch * h + y) * w + x] += row[oy * wo + ox];
          }
        }
      }
}

}  // namespace

Var conv2d(const Var& x, const Var& weight, const Var& bias, Window win) {
  const Dims d = dims_of(x->value);
  const int o = weight->value.dim(0);
  const int ckk = d.c * win.kernel * win.kernel;
  assert(static_cast<int>(weight->value.size()) == o * ckk && static_cast<int>(bias->value.size()) == o);
  const int ho = win.out_size(d.h), wo = win.out_size(d.w);
  Tensor y({d.n, o, ho, wo});
  const auto W = weight->value.mat(o, ckk);
  const auto b = bias->value.mat(o, 1);
  parallel_for(d.n, [&](int n) {
    Matrix col;
    im2col(x->value.data.data() + static_cast<size_t>(n) * d.c * d.h * d.w, d.c, d.h, d.w, win, ho, wo, col);
    MatrixMap out(y.data.data() + static_cast<size_t>(n) * o * ho * wo, o, ho * wo);
    out.noalias() = W * col;
    out.colwise() += b.col(0);
  });
  return make_node(std::move(y), {x, weight, bias}, [d, o, ckk, ho, wo, win](Node& self) {
    Node& X = *self.parents[0];
    Node& Wt = *self.parents[1];
    Node& B = *self.parents[2];
    const auto W = Wt.value.mat(o, ckk);
    std::vector<Matrix> dw(Wt.requires_grad ? d.n : 0);
    float* dx = X.requires_grad ? X.grad_buffer().data.data() : nullptr;
    parallel_for(d.n, [&](int n) {
      const ConstMatrixMap g(self.grad.data.data() + static_cast<size_t>(n) * o * ho * wo, o, ho * wo);
      const size_t img = static_cast<size_t>(n) * d.c * d.h * d.w;
      if (Wt.requires_grad) {
        Matrix col;
        im2col(X.value.data.data() + img, d.c, d.h, d.w, win, ho, wo, col);
        dw[n].noalias() = g * col.transpose();
      }
      if (dx) {
        const Matrix dcol = W.transpose() * g;
        col2im(dcol, d.c, d.h, d.w, win, ho, wo, dx + img);
      }
    });
    if (Wt.requires_grad) {
      auto gw = Wt.grad_buffer().mat(o, ckk);
      for (const auto& m : dw) gw += m;  // sample order: independent of the thread count
    }
    if (B.requires_grad) {
      auto gb = B.grad_buffer().mat(o, 1);
      for (int n = 0; n < d.n; ++n)
        gb += ConstMatrixMap(self.grad.data.data() + static_cast<size_t>(n) * o * ho * wo, o, ho * wo).rowwise().sum();
    }
  });
}

Var max_pool2d(const Var& x, int kernel, int stride) {
  const Dims d = dims_of(x->value);
  const Window win{kernel, stride, 0};
  const int ho = win.out_size(d.h), wo = win.out_size(d.w);
  Tensor y({d.n, d.c, ho, wo});
  auto argmax = std::make_shared<std::vector<size_t>>(y.size());
  parallel_for(d.n * d.c, [&](int plane) {
    const size_t in0 = static_cast<size_t>(plane) * d.h * d.w;
    const size_t out0 = static_cast<size_t>(plane) * ho * wo;
    for (int oy = 0; oy < ho; ++oy)
      for (int ox = 0; ox < wo; ++ox) {
        float best = -std::numeric_limits<float>::infinity();
        size_t at = in0;
        for (int ky = 0; ky < kernel; ++ky)
          for (int kx = 0; kx < kernel; ++kx) {
            const size_t i = in0 + static_cast<size_t>(oy * stride + ky) * d.w + (ox * stride + kx);
            if (x->value[i] > best) best = x->value[i], at = i;
          }
        y[out0 + oy * wo + ox] = best;
        (*argmax)[out0 + oy * wo + ox] = at;
      }
  });
  return make_node(std::move(y), {x}, [argmax](Node& self) {
    Tensor& g = self.parents[0]->grad_buffer();
    for (size_t i = 0; i < self.grad.size(); ++i) g[(*argmax)[i]] += self.grad[i];
  });
}

Var avg_pool2d(const Var& x, int kernel, int stride) {
  const Dims d = dims_of(x->value);
  const Window win{kernel, stride, 0};
  const int ho = win.out_size(d.h), wo = win.out_size(d.w);
  const float inv = 1.0f / static_cast<float>(kernel * kernel);
  Tensor y({d.n, d.c, ho, wo});
  // Visits every (output, input) pair of a window once; `f(out_index, in_index)`.
  auto each = [=](int plane, auto&& f) {
    const size_t in0 = static_cast<size_t>(plane) * d.h * d.w;
    const size_t out0 = static_cast<size_t>(plane) * ho * wo;
    for (int oy = 0; oy < ho; ++oy)
      for (int ox = 0; ox < wo; ++ox)
        for (int ky = 0; ky < kernel; ++ky)
          for (int kx = 0; kx < kernel; ++kx)
            f(out0 + oy * wo + ox, in0 + static_cast<size_t>(oy * stride + ky) * d.w + (ox * stride + kx));
  };
  parallel_for(d.n * d.c, [&](int p) { each(p, [&](size_t o, size_t i) { y[o] += inv * x->value[i]; }); });
  return make_node(std::move(y), {x}, [d, each, inv](Node& self) {
    Tensor& g = self.parents[0]->grad_buffer();
    parallel_for(d.n * d.c, [&](int p) { each(p, [&](size_t o, size_t i) { g[i] += inv * self.grad[o]; }); });
  });
}

Var global_avg_pool(const Var& x) {
  const Dims d = dims_of(x->value);
  const int planes = d.n * d.c, pixels = d.h * d.w;
  Tensor y({d.n, d.c});
  y.mat(planes, 1) = x->value.mat(planes, pixels).rowwise().mean();
  const float inv = 1.0f / static_cast<float>(pixels);
  return make_node(std::move(y), {x}, [planes, pixels, inv](Node& self) {
    self.parents[0]->grad_buffer().mat(planes, pixels).colwise() += inv * self.grad.mat(planes, 1).col(0);
  });
}

Var flatten(const Var& x) {
  const int n = x->value.dim(0);
  return reshape(x, {n, static_cast<int>(x->value.size() / static_cast<size_t>(n))});
}

Conv2d::Conv2d(int in_channels, int out_channels, Window w, Rng& rng) : window(w) {
  const int fan_in = in_channels * w.kernel * w.kernel;
  weight = parameter(init_tensor({out_channels, fan_in}, fan_in, out_channels * w.kernel * w.kernel, Init::kHe, rng));
  bias = parameter(Tensor({out_channels}));
}

}  // namespace toponav::models
