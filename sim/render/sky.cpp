#include "sim/render/sky.h"

#include <algorithm>
#include <cmath>

namespace toponav::sim {
namespace {

float hash_unit(int x, int y) {
  uint32_t h = static_cast<uint32_t>(x) * 0x8da6b343u ^ static_cast<uint32_t>(y) * 0xd8163841u;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

float noise(float x, float y) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const float a = hash_unit(ix, iy), b = hash_unit(ix + 1, iy);
  const float c = hash_unit(ix, iy + 1), d = hash_unit(ix + 1, iy + 1);
  const float ab = a + (b - a) * tx, cd = c + (d - c) * tx;
  return ab + (cd - ab) * ty;
}

float smoothstep(float a, float b, float x) {
  const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

Eigen::Vector3f sky_colour(const Eigen::Vector3f& d, const Eigen::Vector3f& origin, const SkyParams& s) {
  if (d.z() < 0.0f) {
    // The ground plane, fading into the horizon haze with distance (an infinite flat lawn would
    // otherwise show a hard line at the horizon).
    const float t = (origin.z() - s.ground_z) / std::max(-d.z(), 1e-4f);
    const float gx = origin.x() + t * d.x(), gy = origin.y() + t * d.y();
    const float n = 0.85f + 0.2f * noise(gx * 0.35f, gy * 0.35f) + 0.1f * noise(gx * 2.1f, gy * 2.1f);
    const float haze = 1.0f - std::exp(-std::max(t, 0.0f) / 90.0f);
    return (s.ground * n) * (1.0f - haze) + s.horizon * haze;
  }
  const float up = d.z();
  Eigen::Vector3f c = (1.0f - up) * s.horizon + up * s.zenith;
  // Clouds on a virtual layer above: projected coordinates stretch towards the horizon as real
  // ones do, and they thin out towards the zenith so the gradient stays readable.
  if (s.clouds > 0.0f && up > 0.01f) {
    const float k = 1.0f / (up + 0.12f);
    const float u = d.x() * k * 1.6f, v = d.y() * k * 1.6f;
    const float f = 0.65f * noise(u, v) + 0.35f * noise(2.3f * u + 17.0f, 2.3f * v + 5.0f);
    const float cover = smoothstep(1.0f - 0.45f * s.clouds, 1.05f - 0.3f * s.clouds, f) *
                        (1.0f - smoothstep(0.45f, 0.8f, up));
    c = c * (1.0f - 0.85f * cover) + Eigen::Vector3f(0.97f, 0.97f, 0.98f) * (0.85f * cover);
  }
  const float cs = d.dot(s.sun);
  if (cs > 0.9995f) return {1.0f, 0.98f, 0.92f};  // the disc, about 1.8° across
  if (cs > 0.99f) {
    const float g = (cs - 0.99f) / 0.0095f;
    c += Eigen::Vector3f(0.35f, 0.30f, 0.22f) * (g * g);
  }
  return c.cwiseMin(1.0f);
}

}  // namespace toponav::sim
