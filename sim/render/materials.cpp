#include "sim/render/materials.h"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace toponav::sim {
namespace {

/// Integer lattice hash (lowbias32 finaliser): cheap, and good enough that neighbouring boards
/// and tiles do not visibly correlate.
uint32_t hash3(int32_t x, int32_t y, uint32_t seed) {
  uint32_t h = static_cast<uint32_t>(x) * 0x8da6b343u ^ static_cast<uint32_t>(y) * 0xd8163841u ^
               seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

float unit(uint32_t h) { return static_cast<float>(h >> 8) * (1.0f / 16777216.0f); }

/// Smooth 2D value noise in [0, 1), one lattice cell per unit.
float value_noise(float x, float y, uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int32_t ix = static_cast<int32_t>(fx), iy = static_cast<int32_t>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const float a = unit(hash3(ix, iy, seed)), b = unit(hash3(ix + 1, iy, seed));
  const float c = unit(hash3(ix, iy + 1, seed)), d = unit(hash3(ix + 1, iy + 1, seed));
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

/// Signed noise in about [-1, 1].
float snoise(float x, float y, uint32_t seed) { return 2.0f * value_noise(x, y, seed) - 1.0f; }

/// In-plane coordinates of `p` for a face with normal `n` (metres).
void face_coords(const Eigen::Vector3f& p, const Eigen::Vector3f& n, float& u, float& v) {
  const float ax = std::abs(n.x()), ay = std::abs(n.y()), az = std::abs(n.z());
  if (az >= ax && az >= ay) u = p.x(), v = p.y();
  else if (ax >= ay) u = p.y(), v = p.z();
  else u = p.x(), v = p.z();
}

/// 0 inside a joint line of half-width `w` at integer positions of `x`, else 1 (a hard edge reads
/// better than a soft one at panorama resolution).
float joint(float x, float w) {
  const float f = x - std::floor(x);
  return (f < w || f > 1.0f - w) ? 0.0f : 1.0f;
}

/// Boards of width `width` running along u, `length` long, each row's joints shifted at random.
Eigen::Vector3f planks(const Eigen::Vector3f& albedo, float u, float v, float width, float length,
                       float gap, float contrast, uint32_t seed) {
  const float row = std::floor(v / width);
  const int32_t r = static_cast<int32_t>(row);
  const float shifted = u / length + unit(hash3(r, 7, seed));
  const int32_t board = static_cast<int32_t>(std::floor(shifted));
  const uint32_t h = hash3(board, r, seed);
  // Boards differ in shade and a little in hue, as real ones do.
  const float shade = 1.0f + contrast * (unit(h) - 0.5f);
  const float warm = 0.04f * (unit(h >> 3) - 0.5f);
  // Grain: stretched noise along the board plus fine streaks across it.
  const float vb = v / width - row;
  const float wobble = snoise(u * 1.2f, vb * 3.0f + static_cast<float>(board), seed + 11);
  const float grain = 0.05f * wobble + 0.035f * std::sin(40.0f * vb + 4.0f * wobble);
  const float g = shade * (1.0f + grain);
  const float edge = std::min(joint(v / width, gap / width), joint(shifted, gap / length));
  const float k = edge > 0 ? 1.0f : 0.45f;
  return {albedo.x() * g * (1.0f + warm) * k, albedo.y() * g * k, albedo.z() * g * (1.0f - warm) * k};
}

/// A grid of slabs `w` × `h` (rows staggered by `stagger`), per-slab shade, grout lines.
Eigen::Vector3f slabs(const Eigen::Vector3f& albedo, const Eigen::Vector3f& grout, float u, float v,
                      float w, float h, float stagger, float grout_w, float contrast, float noise,
                      uint32_t seed) {
  const float rv = v / h;
  const int32_t row = static_cast<int32_t>(std::floor(rv));
  const float ru = u / w + stagger * static_cast<float>(row & 1);
  const int32_t col = static_cast<int32_t>(std::floor(ru));
  if (joint(ru, grout_w / w) == 0.0f || joint(rv, grout_w / h) == 0.0f) return grout;
  const uint32_t hh = hash3(col, row, seed);
  const float shade = 1.0f + contrast * (unit(hh) - 0.5f) + noise * snoise(u * 6.0f, v * 6.0f, seed + 3);
  const float hue = 0.5f * contrast * (unit(hh >> 5) - 0.5f);
  return {albedo.x() * shade * (1.0f + hue), albedo.y() * shade, albedo.z() * shade * (1.0f - hue)};
}

}  // namespace

Pattern material_pattern(const Material& m) {
  if (m.pattern > static_cast<int>(Pattern::kInfer) && m.pattern <= static_cast<int>(Pattern::kCeiling))
    return static_cast<Pattern>(m.pattern);
  const std::string_view name = m.name;
  auto starts = [&](std::string_view p) { return name.substr(0, p.size()) == p; };
  if (starts("paint_") || starts("wall_")) return Pattern::kPlaster;
  if (starts("floor_oak") || starts("floor_walnut") || starts("floor_wood") || starts("stair_wood"))
    return Pattern::kPlanks;
  if (starts("floor_tile")) return Pattern::kTiles;
  if (starts("floor_carpet")) return Pattern::kCarpet;
  if (starts("floor_slate") || starts("floor_stone")) return Pattern::kSlate;
  if (starts("floor_deck")) return Pattern::kDeck;
  if (starts("ceiling_")) return Pattern::kCeiling;
  return Pattern::kPlain;
}

PatternVariant pattern_variant(uint64_t key) {
  const uint32_t a = hash3(static_cast<int32_t>(key), static_cast<int32_t>(key >> 32), 0x5bd1e995u);
  const uint32_t b = hash3(static_cast<int32_t>(a), 17, 0x27d4eb2fu);
  PatternVariant v;
  v.seed = a;
  v.scale = 0.8f + 0.45f * unit(b);
  v.rotate = (a >> 31) != 0;
  // ±6 % brightness and a faint warm/cool shift: rooms sharing a paint are not identical.
  const float bright = 1.0f + 0.12f * (unit(a >> 1) - 0.5f);
  const float warm = 0.05f * (unit(b >> 2) - 0.5f);
  v.tint = {bright * (1.0f + warm), bright, bright * (1.0f - warm)};
  return v;
}

Eigen::Vector3f pattern_albedo(Pattern pattern, const Eigen::Vector3f& albedo, const Eigen::Vector3f& p,
                               const Eigen::Vector3f& n, const PatternVariant& var) {
  const Eigen::Vector3f base = albedo.cwiseProduct(var.tint);
  float u, v;
  face_coords(p, n, u, v);
  const uint32_t s = var.seed;
  switch (pattern) {
    case Pattern::kInfer:
    case Pattern::kPlain:
      return albedo;
    case Pattern::kPlaster: {
      return base * (1.0f + 0.035f * snoise(u * 1.3f, v * 1.3f, s));
    }
    case Pattern::kCeiling:
      return base;  // the variant's tint only: noise this faint does not show on a lamplit ceiling
    case Pattern::kPlanks:
      if (var.rotate) std::swap(u, v);
      return planks(base, u, v, 0.15f * var.scale, 1.6f, 0.004f, 0.30f, s);
    case Pattern::kDeck:
      if (var.rotate) std::swap(u, v);
      return planks(base * (1.0f + 0.08f * snoise(u * 0.7f, v * 0.7f, s + 9)), u, v, 0.14f * var.scale, 2.4f,
                    0.009f, 0.22f, s);
    case Pattern::kTiles: {
      const float size = 0.30f * var.scale;
      const Eigen::Vector3f grout = 0.5f * base + Eigen::Vector3f::Constant(0.12f);
      return slabs(base, grout, u, v, size, size, 0.0f, 0.003f, 0.06f, 0.01f, s);
    }
    case Pattern::kSlate: {
      const float w = 0.60f * var.scale, h = 0.40f * var.scale;
      return slabs(base, 0.45f * base, u, v, w, h, 0.5f, 0.004f, 0.35f, 0.05f, s);
    }
    case Pattern::kCarpet: {
      const float m = 1.0f + 0.10f * snoise(u * 3.0f, v * 3.0f, s) + 0.08f * snoise(u * 60.0f, v * 60.0f, s + 2);
      return base * m;
    }
  }
  return albedo;
}

}  // namespace toponav::sim
