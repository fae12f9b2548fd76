#pragma once
/// @file
/// @brief Seeded random numbers and weight initialisation (He, Xavier).
///
/// Built on std::mt19937_64, whose output sequence the C++ standard fixes, with our own uniform
/// and Box–Muller normal transforms (the standard distributions differ between libraries), so a
/// seed gives the same weights on every platform.
#include <cstdint>
#include <random>

#include "models/tensor.h"

namespace toponav::models {

/// @brief Deterministic random source for initialisation and data shuffling.
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform();
  /// Standard normal.
  double normal();
  /// Uniform integer in [0, n).
  int index(int n);

 private:
  std::mt19937_64 engine_;
};

enum class Init {
  kHe,      //!< normal, std sqrt(2 / fan_in): layers followed by ReLU
  kXavier,  //!< uniform, ±sqrt(6 / (fan_in + fan_out)): tanh / sigmoid / linear outputs
};

/// A tensor of the given shape drawn for a layer with these fans.
Tensor init_tensor(Shape shape, int fan_in, int fan_out, Init kind, Rng& rng);

}  // namespace toponav::models
