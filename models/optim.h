#pragma once
/// @file
/// @brief Adam with optional decoupled weight decay (AdamW).
#include <vector>

#include "models/autograd.h"

namespace toponav::models {

/// @brief Adam's hyper-parameters.
struct AdamConfig {
  float lr = 1e-3f;           //!< step size
  float beta1 = 0.9f;         //!< first-moment decay
  float beta2 = 0.999f;       //!< second-moment decay
  float eps = 1e-8f;          //!< added to √v
  float weight_decay = 0.0f;  //!< decoupled: w ← w − lr·wd·w each step (0 = plain Adam)
};

/// @brief Adam over a fixed list of parameters; parameters without a gradient are skipped.
class Adam {
 public:
  Adam(std::vector<Var> params, AdamConfig config = {});
  /// One update from the accumulated gradients, at the configured step size.
  void step() { step(config_.lr); }
  /// One update at step size `lr` (a schedule's; weight decay scales with it, as AdamW's).
  void step(float lr);
  /// Clears the gradients for the next batch.
  void zero_grad() { models::zero_grad(params_); }
  int steps() const { return t_; }

 private:
  std::vector<Var> params_;
  const AdamConfig config_;
  std::vector<std::vector<float>> m_, v_;
  int t_ = 0;
};

}  // namespace toponav::models
