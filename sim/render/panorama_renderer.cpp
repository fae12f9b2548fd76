#include "sim/render/panorama_renderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <string>
#include <thread>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "core/hash.h"
#include "sim/bounds.h"
#include "sim/error.h"
#include "sim/ray_scene.h"
#include "sim/render/room_lights.h"
#include "sim/render/texture_store.h"

namespace toponav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTile = 4;           // 4×4 pixels = one 16-ray packet
constexpr int kMaxSize = 16384;    // px; guards against absurd allocations from a typo
constexpr int kSrgbLutSize = 4096; // linear steps of 1/4095 are finer than 8-bit sRGB near black
constexpr float kToneMax = 4.0f;   // linear radiance the lit tone curve covers (sunlit white ~2.4)
constexpr int kToneLutSize = 16384;
constexpr float kShadowOffset = 1e-3f;  // m off the surface, on the side the camera sees

// Light colours (linear RGB): warm lamps, a slightly warm sun and a cool sky fill, so the sunlit
// patches and the lamplit room read as different light, as they do in photographs.
const Eigen::Vector3f kLampColour(1.00f, 0.92f, 0.80f);
const Eigen::Vector3f kSunColour(1.00f, 0.96f, 0.88f);
const Eigen::Vector3f kSkyFill(0.92f, 0.96f, 1.04f);
const Eigen::Vector3f kLampGlow(3.0f, 2.9f, 2.6f);  // the fixture itself, tone mapped to near white
constexpr float kLampRadius = 0.16f;  // m

float srgb_encode(float c) {
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

uint8_t to_byte(float c) {
  return static_cast<uint8_t>(std::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f);
}

float srgb_decode(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

/// Identity up to 0.8, then a soft shoulder towards 1: sunlit patches stay textured instead of
/// clipping to flat white.
float tone_curve(float x) {
  constexpr float knee = 0.8f;
  return x <= knee ? x : knee + (1.0f - knee) * (1.0f - std::exp(-(x - knee) / (1.0f - knee)));
}

// Pattern variants are keyed by core/hash.h's fnv1a (stable across standard libraries, as the
// golden images need).
using toponav::fnv1a;

RenderConfig checked(RenderConfig c) {
  if (c.threads < 1) throw Error("render config", "threads must be >= 1, got " + std::to_string(c.threads));
  if (!(c.ambient >= 0 && c.diffuse >= 0 && c.headlight >= 0))
    throw Error("render config", "ambient, diffuse and headlight must be >= 0");
  const LitConfig& l = c.lit;
  if (!(l.ambient >= 0 && l.room_light >= 0 && l.sun >= 0 && l.headlight >= 0 && l.light_drop >= 0))
    throw Error("render config", "lit ambient, room_light, sun, headlight and light_drop must be >= 0");
  if (!(l.ao >= 0 && l.ao <= 1)) throw Error("render config", "lit ao must be in [0, 1]");
  if (!(c.clouds >= 0 && c.clouds <= 1)) throw Error("render config", "clouds must be in [0, 1]");
  if (!(c.light_direction.norm() > 0)) throw Error("render config", "light_direction must be non-zero");
  c.light_direction.normalize();
  return c;
}

void check_size(int width, int height) {
  if (width < 1 || height < 1 || width > kMaxSize || height > kMaxSize)
    throw Error("render", "image size " + std::to_string(width) + "x" + std::to_string(height) +
                              " outside 1.." + std::to_string(kMaxSize));
}

void check_mesh(const Building& b) {
  if (!b.mesh) throw Error(b.id, "no mesh: graph-only building");
  const TriangleMesh& m = *b.mesh;
  const size_t n = m.triangles.size();
  if (m.tri_region.size() != n || m.tri_object.size() != n || m.tri_material.size() != n ||
      m.tri_flags.size() != n)
    throw Error(b.id, "mesh: per-triangle arrays do not match " + std::to_string(n) + " triangles");
  for (size_t i = 0; i < n; ++i) {
    for (uint32_t v : m.triangles[i])
      if (v >= m.vertices.size())
        throw Error(b.id, "mesh: triangle " + std::to_string(i) + " uses vertex " + std::to_string(v) +
                              " of " + std::to_string(m.vertices.size()));
    const int mat = m.tri_material[i];
    if (mat < 0 || static_cast<size_t>(mat) >= m.materials.size())
      throw Error(b.id, "mesh: triangle " + std::to_string(i) + " has material " + std::to_string(mat) +
                            " of " + std::to_string(m.materials.size()));
  }
}

/// Flush-to-zero and denormals-are-zero for the current thread, restored on scope exit. Embree
/// asks for them on every thread that traces (speed), and all threads must agree or a denormal
/// could make the bytes depend on which thread rendered a strip.
class ScopedFlushDenormals {
 public:
#if defined(__SSE__)
  ScopedFlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }  // FTZ | DAZ
  ~ScopedFlushDenormals() { _mm_setcsr(saved_); }
 private:
  unsigned saved_;
#endif
};

/// The camera's orthonormal frame: forward looks at (heading, elevation), right is clockwise.
struct Frame {
  Eigen::Vector3f forward, right, up;
};

Frame camera_frame(double heading, double elevation) {
  const Eigen::Vector3f level(static_cast<float>(std::sin(heading)), static_cast<float>(std::cos(heading)), 0.0f);
  const Eigen::Vector3f right(static_cast<float>(std::cos(heading)), static_cast<float>(-std::sin(heading)), 0.0f);
  const float ce = static_cast<float>(std::cos(elevation)), se = static_cast<float>(std::sin(elevation));
  const Eigen::Vector3f z = Eigen::Vector3f::UnitZ();
  return {ce * level + se * z, right, -se * level + ce * z};
}

}  // namespace

Eigen::Vector3f view_direction(double heading, double elevation) {
  const double ce = std::cos(elevation);
  return Eigen::Vector3d(std::sin(heading) * ce, std::cos(heading) * ce, std::sin(elevation)).cast<float>();
}

Eigen::Vector3f panorama_direction(int x, int y, int width, int height, double heading, double elevation) {
  const double a = (x + 0.5) / width * 2.0 * kPi - kPi;
  const double b = kPi / 2 - (y + 0.5) / height * kPi;
  const Frame f = camera_frame(heading, elevation);
  const float cb = static_cast<float>(std::cos(b));
  return cb * (static_cast<float>(std::sin(a)) * f.right + static_cast<float>(std::cos(a)) * f.forward) +
         static_cast<float>(std::sin(b)) * f.up;
}

Eigen::Vector3f perspective_direction(int x, int y, int width, int height, double heading,
                                      double elevation, double vfov) {
  const Frame f = camera_frame(heading, elevation);
  const double ty = std::tan(vfov / 2), tx = ty * width / height;
  const float u = static_cast<float>(((x + 0.5) / width * 2.0 - 1.0) * tx);
  const float v = static_cast<float>((1.0 - (y + 0.5) / height * 2.0) * ty);
  return (f.forward + u * f.right + v * f.up).normalized();
}

/// Per-render direction generator; tables make a pixel's direction a few multiply-adds.
struct PanoramaRenderer::Camera {
  Frame frame;
  bool panorama = true;
  std::vector<float> col_sin, col_cos;  // panorama: relative heading per column
  std::vector<float> row_sin, row_cos;  // panorama: elevation per row
  float tan_x = 0, tan_y = 0;           // pinhole: half-extent of the image plane at distance 1
  int width = 0, height = 0;

  /// Plain float math: this runs once per ray, and Eigen's expression loops did not inline here.
  void direction(int x, int y, float& dx, float& dy, float& dz) const {
    const Eigen::Vector3f &f = frame.forward, &r = frame.right, &u = frame.up;
    float a, b, c, n = 1.0f;  // weights of right, forward, up
    if (panorama) {
      a = row_cos[y] * col_sin[x];
      b = row_cos[y] * col_cos[x];
      c = row_sin[y];
    } else {
      a = ((x + 0.5f) / width * 2.0f - 1.0f) * tan_x;
      b = 1.0f;
      c = (1.0f - (y + 0.5f) / height * 2.0f) * tan_y;
      n = 1.0f / std::sqrt(a * a + b * b + c * c);
    }
    dx = n * (a * r.x() + b * f.x() + c * u.x());
    dy = n * (a * r.y() + b * f.y() + c * u.y());
    dz = n * (a * r.z() + b * f.z() + c * u.z());
  }
};

/// What a material contributes before lighting.
struct PanoramaRenderer::MaterialInfo {
  Eigen::Vector3f albedo;                   //!< linear RGB
  Pattern pattern = Pattern::kPlain;
  const TextureImage* texture = nullptr;    //!< owned by textures_
};

/// One primary hit, as the shading functions see it.
struct PanoramaRenderer::Surface {
  Eigen::Vector3f p;   //!< hit point, m
  Eigen::Vector3f n;   //!< unit normal facing the camera
  Eigen::Vector3f d;   //!< unit ray direction
  int tri = -1;
  float u = 0, v = 0;  //!< barycentrics (valid when textured_)
};

PanoramaRenderer::PanoramaRenderer(const Building& building, RenderConfig config)
    : config_(checked(config)) {
  check_mesh(building);
  const TriangleMesh& m = *building.mesh;
  scene_ = std::make_unique<RayScene>(m);  // door leaves (kTriPassable) are drawn
  tris_.resize(m.num_triangles());
  for (size_t t = 0; t < m.num_triangles(); ++t)
    tris_[t] = {m.tri_region[t], m.tri_object[t], m.tri_material[t], 0};
  // A mesh without a store still shows absolute-path textures (a store with no furniture root).
  textures_ = m.textures ? m.textures : std::make_shared<TextureStore>(std::filesystem::path());
  for (const Material& mat : m.materials) {
    MaterialInfo mi{mat.albedo, material_pattern(mat), nullptr};
    if (config_.textures && !mat.texture.empty()) mi.texture = textures_->find(mat.texture);
    textured_ = textured_ || mi.texture;
    materials_.push_back(mi);
  }
  if (textured_ && m.uvs.size() == m.vertices.size()) {
    tri_uv_.resize(m.num_triangles());
    for (size_t t = 0; t < m.num_triangles(); ++t)
      for (int k = 0; k < 3; ++k) tri_uv_[t][k] = m.uvs[m.triangles[t][k]];
  } else {
    textured_ = false;  // textures need UVs; without them the albedo alone is used
    for (MaterialInfo& mi : materials_) mi.texture = nullptr;
  }

  // One pattern variant per (region, material): rooms sharing a paint or a floor still differ.
  const uint64_t building_key = fnv1a(building.id);
  std::map<std::pair<int, int>, uint32_t> variant_of;
  std::pair<int, int> last{-2, -2};  // consecutive triangles mostly share both: skip the map
  uint32_t last_variant = 0;
  for (size_t t = 0; t < m.num_triangles(); ++t) {
    const auto key = std::make_pair(m.tri_region[t], m.tri_material[t]);
    if (key != last) {
      auto [it, fresh] = variant_of.try_emplace(key, static_cast<uint32_t>(variants_.size()));
      if (fresh)
        variants_.push_back(pattern_variant(building_key ^ (static_cast<uint64_t>(key.first + 1) * 0x9E3779B97F4A7C15ull) ^
                                            (static_cast<uint64_t>(key.second) << 40)));
      last = key;
      last_variant = it->second;
    }
    tris_[t].variant = last_variant;
  }

  Aabb bounds;
  for (const Eigen::Vector3f& v : m.vertices) bounds.grow(v);
  if (m.vertices.empty()) bounds.lo = bounds.hi = Eigen::Vector3f::Zero();
  scene_extent_ = (bounds.hi - bounds.lo).norm() + 1.0f;
  sky_.horizon = config_.sky_horizon;
  sky_.zenith = config_.sky_zenith;
  sky_.ground = config_.ground;
  sky_.sun = config_.light_direction;
  sky_.clouds = config_.clouds;
  sky_.ground_z = bounds.lo.z();

  if (config_.shading == Shading::kLit)
    lights_ = std::make_unique<RoomLights>(m, building.regions, config_.light_direction, config_.lit.light_drop);

  to_srgb_.resize(kSrgbLutSize);
  for (int i = 0; i < kSrgbLutSize; ++i)
    to_srgb_[i] = to_byte(srgb_encode(static_cast<float>(i) / (kSrgbLutSize - 1)));
  tone_.resize(kToneLutSize);
  for (int i = 0; i < kToneLutSize; ++i)
    tone_[i] = to_byte(srgb_encode(tone_curve(kToneMax * static_cast<float>(i) / (kToneLutSize - 1))));
  srgb_to_linear_.resize(256);
  for (int i = 0; i < 256; ++i) srgb_to_linear_[i] = srgb_decode(static_cast<float>(i) / 255.0f);
}

PanoramaRenderer::~PanoramaRenderer() = default;

namespace {

/// Rays from a non-finite or float-overflowing pose abort inside Embree: refuse them here, where
/// every render starts.
void check_pose(const Eigen::Vector3f& position, double heading, double elevation) {
  if (!position.allFinite() || position.cwiseAbs().maxCoeff() > static_cast<float>(kMaxCoordinate))
    throw Error("camera", "position is not finite or beyond 1e6 m");
  if (!std::isfinite(heading) || std::abs(heading) > kMaxAngle || !std::isfinite(elevation) || std::abs(elevation) > kMaxAngle)
    throw Error("camera", "heading or elevation is not a finite angle");
}

}  // namespace

RenderOutput PanoramaRenderer::render_panorama(const Eigen::Vector3f& position, double heading,
                                               int width, int height, double elevation) const {
  RenderOutput out;
  render_panorama_into(out, position, heading, width, height, elevation);
  return out;
}

void PanoramaRenderer::render_panorama_into(RenderOutput& out, const Eigen::Vector3f& position,
                                            double heading, int width, int height,
                                            double elevation) const {
  check_size(width, height);
  check_pose(position, heading, elevation);
  Camera cam;
  cam.frame = camera_frame(heading, elevation);
  cam.width = width;
  cam.height = height;
  for (int x = 0; x < width; ++x) {
    const double a = (x + 0.5) / width * 2.0 * kPi - kPi;
    cam.col_sin.push_back(static_cast<float>(std::sin(a)));
    cam.col_cos.push_back(static_cast<float>(std::cos(a)));
  }
  for (int y = 0; y < height; ++y) {
    const double b = kPi / 2 - (y + 0.5) / height * kPi;
    cam.row_sin.push_back(static_cast<float>(std::sin(b)));
    cam.row_cos.push_back(static_cast<float>(std::cos(b)));
  }
  out.width = width;
  out.height = height;
  render(position, cam, out);
}

RenderOutput PanoramaRenderer::render_perspective(const Eigen::Vector3f& position, double heading,
                                                  double elevation, double vfov, int width,
                                                  int height) const {
  check_pose(position, heading, elevation);
  check_size(width, height);
  if (!(vfov > 0 && vfov < kPi)) throw Error("render", "vfov must be in (0, pi) radians");
  Camera cam;
  cam.panorama = false;
  cam.frame = camera_frame(heading, elevation);
  cam.width = width;
  cam.height = height;
  cam.tan_y = static_cast<float>(std::tan(vfov / 2));
  cam.tan_x = cam.tan_y * width / height;
  RenderOutput out;
  out.width = width;
  out.height = height;
  render(position, cam, out);
  return out;
}

void PanoramaRenderer::render(const Eigen::Vector3f& position, const Camera& cam, RenderOutput& out) const {
  // Every pixel is written below (but the colour of an ids-only render, cleared once here), so
  // resizing (a no-op for a reused buffer) is all it takes.
  const size_t n = static_cast<size_t>(out.width) * out.height;
  out.rgb.resize(3 * n);
  out.depth.resize(n);
  out.region.resize(n);
  out.object.resize(n);
  if (config_.shading == Shading::kNone) std::fill(out.rgb.begin(), out.rgb.end(), uint8_t{0});

  // Strips of one tile row are handed out dynamically: rows looking at the ceiling cost less
  // than rows looking at furniture, so a static split would leave a thread idle.
  const int strips = (out.height + kTile - 1) / kTile;
  std::atomic<int> next{0};
  auto work = [&] {
    const ScopedFlushDenormals ftz;
    for (int s = next++; s < strips; s = next++) render_tile_row(position, cam, s * kTile, out);
  };
  const int workers = std::min(config_.threads, strips);
  std::vector<std::thread> pool;
  for (int i = 1; i < workers; ++i) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

Eigen::Vector3f PanoramaRenderer::surface_albedo(const Surface& s) const {
  const MaterialInfo& mi = materials_[tris_[s.tri].material];
  if (!config_.textures) return mi.albedo;
  if (mi.texture) {
    const auto& t = tri_uv_[s.tri];
    const Eigen::Vector2f uv = (1.0f - s.u - s.v) * t[0] + s.u * t[1] + s.v * t[2];
    const TextureImage& img = *mi.texture;
    // Bilinear, repeating; v grows upwards (OBJ convention, building.h).
    const float w = static_cast<float>(img.width), h = static_cast<float>(img.height);
    float fx = uv.x() * w - 0.5f, fy = (1.0f - uv.y()) * h - 0.5f;
    fx -= w * std::floor(fx / w);  // into [0, w): repeat
    fy -= h * std::floor(fy / h);
    const int x0 = std::min(static_cast<int>(fx), img.width - 1), y0 = std::min(static_cast<int>(fy), img.height - 1);
    const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
    const int x1 = x0 + 1 == img.width ? 0 : x0 + 1, y1 = y0 + 1 == img.height ? 0 : y0 + 1;
    const uint8_t *p00 = img.pixel(x0, y0), *p10 = img.pixel(x1, y0), *p01 = img.pixel(x0, y1), *p11 = img.pixel(x1, y1);
    Eigen::Vector3f texel;
    for (int c = 0; c < 3; ++c) {
      const float top = (1 - ax) * srgb_to_linear_[p00[c]] + ax * srgb_to_linear_[p10[c]];
      const float bottom = (1 - ax) * srgb_to_linear_[p01[c]] + ax * srgb_to_linear_[p11[c]];
      texel[c] = (1 - ay) * top + ay * bottom;
    }
    return mi.albedo.cwiseProduct(texel);
  }
  if (mi.pattern == Pattern::kPlain) return mi.albedo;
  return pattern_albedo(mi.pattern, mi.albedo, s.p, s.n, variants_[tris_[s.tri].variant]);
}

Eigen::Vector3f PanoramaRenderer::lit_radiance(const Surface& s, const Eigen::Vector3f& albedo) const {
  const LitConfig& c = config_.lit;
  const RoomLight* L = lights_->find(tris_[s.tri].region);
  const Eigen::Vector3f po = s.p + kShadowOffset * s.n;
  const float occ = (L && c.ao > 0) ? RoomLights::occlusion(*L, s.p) : 0.0f;
  // Light bounced off a lamplit floor reaches what faces down (ceilings, lintels) more than what
  // faces up: without it ceilings of lamplit rooms look unlit.
  const float bounce = (L && L->lamp) ? 1.0f + 0.6f * std::max(0.0f, -s.n.z()) : 1.0f;
  Eigen::Vector3f e = kSkyFill * (c.ambient * bounce * (1.0f - c.ao * occ));

  if (L && L->lamp && c.room_light > 0) {
    const Eigen::Vector3f q = RoomLights::nearest(*L, s.p);
    // The fixture: a glowing disc (or strip) on the ceiling right above the light.
    if (s.n.z() < -0.9f && s.p.z() > q.z() && (s.p - q).head<2>().squaredNorm() < kLampRadius * kLampRadius)
      return kLampGlow;
    const Eigen::Vector3f l = q - s.p;
    const float d2 = l.squaredNorm();
    const float inv_d = 1.0f / std::sqrt(d2);
    const float cos_l = s.n.dot(l) * inv_d;
    if (cos_l > 0) {
      // A ceiling fixture throws its light downwards: a quarter of it sideways and up.
      const float lobe = 0.25f + 0.75f * std::max(0.0f, l.z() * inv_d);
      const bool lit = !c.shadows || RoomLights::surely_clear(*L, po, q) || !scene_->occluded(po, q);
      if (lit) e += kLampColour * (c.room_light * lobe * cos_l / (1.0f + d2 / (L->reach * L->reach)));
    }
  }
  const float cos_s = s.n.dot(config_.light_direction);
  if (c.sun > 0 && cos_s > 0) {
    bool lit;
    if (!c.shadows) lit = !(L && L->lamp);  // without shadow rays only open-topped regions see the sun
    else if (L && RoomLights::surely_blocked(*L, po, config_.light_direction)) lit = false;
    else lit = !scene_->occluded(po, po + scene_extent_ * config_.light_direction);
    if (lit) e += kSunColour * (c.sun * cos_s);
  }
  e += Eigen::Vector3f::Constant(c.headlight * std::max(0.0f, -s.n.dot(s.d)));
  return albedo.cwiseProduct(e);
}

void PanoramaRenderer::render_tile_row(const Eigen::Vector3f& p, const Camera& cam, int y0,
                                       RenderOutput& out) const {
  alignas(64) int valid[16];
  alignas(64) float ox[16], oy[16], oz[16], dx[16], dy[16], dz[16], t[16], nx[16], ny[16], nz[16];
  alignas(64) float bu[16], bv[16];
  alignas(64) int tri[16];
  std::fill_n(ox, 16, p.x());
  std::fill_n(oy, 16, p.y());
  std::fill_n(oz, 16, p.z());
  const Shading shading = config_.shading;
  const bool bary = textured_ && shading != Shading::kNone;

  for (int x0 = 0; x0 < out.width; x0 += kTile) {
    for (int i = 0; i < 16; ++i) {
      const int x = x0 + i % kTile, y = y0 + i / kTile;
      valid[i] = x < out.width && y < out.height;
      if (valid[i]) cam.direction(x, y, dx[i], dy[i], dz[i]);
      else dx[i] = dy[i] = 0.0f, dz[i] = 1.0f;
    }
    scene_->intersect16(valid, ox, oy, oz, dx, dy, dz, t, tri, nx, ny, nz, bary ? bu : nullptr,
                        bary ? bv : nullptr);
    // Furniture hits land on scattered triangles: fetch all 16 records before shading the first.
    for (int i = 0; i < 16; ++i)
      if (tri[i] >= 0) {
        __builtin_prefetch(&tris_[tri[i]]);
        if (bary) __builtin_prefetch(&tri_uv_[tri[i]]);
      }

    for (int i = 0; i < 16; ++i) {
      if (!valid[i]) continue;
      const size_t k = out.index(x0 + i % kTile, y0 + i / kTile);
      uint8_t* rgb = &out.rgb[3 * k];
      const Eigen::Vector3f d(dx[i], dy[i], dz[i]);
      if (tri[i] < 0) {
        out.depth[k] = kDepthMiss;
        out.region[k] = -1;
        out.object[k] = -1;
        if (shading == Shading::kNone) continue;
        const Eigen::Vector3f sky = sky_colour(d, p, sky_);
        for (int c = 0; c < 3; ++c) rgb[c] = to_byte(sky[c]);
        continue;
      }
      out.depth[k] = t[i];
      const TriInfo& ti = tris_[tri[i]];
      out.region[k] = ti.region;
      out.object[k] = ti.object;
      if (shading == Shading::kNone) continue;
      Surface s;
      s.d = d;
      s.n = Eigen::Vector3f(nx[i], ny[i], nz[i]);
      if (s.n.dot(d) > 0) s.n = -s.n;  // Embree's normal follows winding; shade the side we see
      s.p = p + t[i] * d;
      s.tri = tri[i];
      if (textured_) s.u = bu[i], s.v = bv[i];
      const Eigen::Vector3f albedo = surface_albedo(s);
      if (shading == Shading::kPlain) {
        const float shade = config_.ambient + config_.diffuse * std::max(0.0f, s.n.dot(config_.light_direction)) +
                            config_.headlight * std::max(0.0f, -s.n.dot(d));
        for (int c = 0; c < 3; ++c) {
          const float lin = std::clamp(albedo[c] * shade, 0.0f, 1.0f);
          rgb[c] = to_srgb_[static_cast<int>(lin * (kSrgbLutSize - 1) + 0.5f)];
        }
        continue;
      }
      const Eigen::Vector3f lin = lit_radiance(s, albedo);
      for (int c = 0; c < 3; ++c) {
        const float x = std::clamp(lin[c], 0.0f, kToneMax) * ((kToneLutSize - 1) / kToneMax);
        rgb[c] = tone_[static_cast<int>(x + 0.5f)];
      }
    }
  }
}

}  // namespace toponav::sim
