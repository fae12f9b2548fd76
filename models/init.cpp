#include "models/init.h"

#include <cmath>

namespace toponav::models {

double Rng::uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double Rng::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

int Rng::index(int n) { return static_cast<int>(uniform() * n); }

Tensor init_tensor(Shape shape, int fan_in, int fan_out, Init kind, Rng& rng) {
  Tensor t(std::move(shape));
  if (kind == Init::kHe) {
    const double sd = std::sqrt(2.0 / fan_in);
    for (auto& v : t.data) v = static_cast<float>(sd * rng.normal());
  } else {
    const double a = std::sqrt(6.0 / (fan_in + fan_out));
    for (auto& v : t.data) v = static_cast<float>(a * (2.0 * rng.uniform() - 1.0));
  }
  return t;
}

}  // namespace toponav::models
