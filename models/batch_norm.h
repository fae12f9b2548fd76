#pragma once
/// @file
/// @brief Batch normalisation per channel of [N, C] or [N, C, H, W], with train / eval modes.
#include "models/autograd.h"

namespace toponav::models {

/// @brief Batch normalisation: in training, each channel is normalised by the batch's mean and
/// variance (over N and the spatial positions) and the running estimates are updated; in
/// evaluation the running estimates are used, so one sample's output does not depend on the batch.
///
/// `params()` lists the running mean and variance too (as leaves without gradient), so the weight
/// file stores them; Adam skips them because they never receive a gradient.
struct BatchNorm {
  Var gain, bias;                  //!< [C], learned
  Var running_mean, running_var;   //!< [C], estimated
  float momentum = 0.1f;           //!< running ← (1 − momentum)·running + momentum·batch
  float eps = 1e-5f;               //!< added to the variance

  explicit BatchNorm(int channels);
  /// Training mode: batch statistics; updates the running estimates (unbiased variance).
  Var train(const Var& x);
  /// Evaluation mode: running estimates; an affine map per channel.
  Var eval(const Var& x) const;
  NamedParams params() const;
};

}  // namespace toponav::models
