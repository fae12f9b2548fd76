#pragma once
/// @file
/// @brief Convolution (im2col + matrix product) and pooling on [N, C, H, W] images.
///
/// The batch is split over threads (models/parallel.h); the weight gradient is summed over
/// samples in sample order, so results do not depend on the thread count.
#include "models/autograd.h"
#include "models/init.h"

namespace toponav::models {

/// @brief Geometry of a square-kernel convolution or pooling window.
struct Window {
  int kernel = 3;   //!< side, pixels
  int stride = 1;   //!< pixels
  int padding = 0;  //!< zeros on each side, pixels
  int out_size(int in) const { return (in + 2 * padding - kernel) / stride + 1; }
};

/// x [N, C, H, W], weight [O, C·k·k], bias [O] → [N, O, H', W'].
Var conv2d(const Var& x, const Var& weight, const Var& bias, Window w);
/// Maximum over each window (no padding) → [N, C, H', W'].
Var max_pool2d(const Var& x, int kernel, int stride);
/// Mean over each window (no padding) → [N, C, H', W'].
Var avg_pool2d(const Var& x, int kernel, int stride);
/// Mean over H and W → [N, C].
Var global_avg_pool(const Var& x);
/// [N, ...] → [N, product of the rest].
Var flatten(const Var& x);

/// @brief A convolution layer with its parameters (He initialisation).
struct Conv2d {
  Var weight, bias;
  Window window;
  Conv2d(int in_channels, int out_channels, Window window, Rng& rng);
  Var operator()(const Var& x) const { return conv2d(x, weight, bias, window); }
  NamedParams params() const { return {{"weight", weight}, {"bias", bias}}; }
};

}  // namespace toponav::models
