#include "sim/panorama_renderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <thread>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "sim/error.h"
#include "sim/ray_scene.h"

namespace toponav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTile = 4;           // 4×4 pixels = one 16-ray packet
constexpr int kMaxSize = 16384;    // px; guards against absurd allocations from a typo
constexpr int kSrgbLutSize = 4096; // linear steps of 1/4095 are finer than 8-bit sRGB near black

float srgb_encode(float c) {
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

uint8_t to_byte(float c) {
  return static_cast<uint8_t>(std::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f);
}

RenderConfig checked(RenderConfig c) {
  if (c.threads < 1) throw Error("render config", "threads must be >= 1, got " + std::to_string(c.threads));
  if (!(c.ambient >= 0 && c.diffuse >= 0 && c.headlight >= 0))
    throw Error("render config", "ambient, diffuse and headlight must be >= 0");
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

PanoramaRenderer::PanoramaRenderer(const Building& building, RenderConfig config)
    : config_(checked(config)) {
  check_mesh(building);
  const TriangleMesh& m = *building.mesh;
  scene_ = std::make_unique<RayScene>(m);  // door leaves (kTriPassable) are drawn
  tri_region_ = m.tri_region;
  tri_object_ = m.tri_object;
  tri_albedo_.reserve(m.num_triangles());
  for (int mat : m.tri_material) tri_albedo_.push_back(m.materials[mat].albedo);
  to_srgb_.resize(kSrgbLutSize);
  for (int i = 0; i < kSrgbLutSize; ++i)
    to_srgb_[i] = to_byte(srgb_encode(static_cast<float>(i) / (kSrgbLutSize - 1)));
}

PanoramaRenderer::~PanoramaRenderer() = default;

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
  // Every pixel is written below, so resizing (a no-op for a reused buffer) is all it takes.
  const size_t n = static_cast<size_t>(out.width) * out.height;
  out.rgb.resize(3 * n);
  out.depth.resize(n);
  out.region.resize(n);
  out.object.resize(n);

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

void PanoramaRenderer::render_tile_row(const Eigen::Vector3f& p, const Camera& cam, int y0,
                                       RenderOutput& out) const {
  alignas(64) int valid[16];
  alignas(64) float ox[16], oy[16], oz[16], dx[16], dy[16], dz[16], t[16], nx[16], ny[16], nz[16];
  alignas(64) int tri[16];
  std::fill_n(ox, 16, p.x());
  std::fill_n(oy, 16, p.y());
  std::fill_n(oz, 16, p.z());
  const Eigen::Vector3f& light = config_.light_direction;

  for (int x0 = 0; x0 < out.width; x0 += kTile) {
    for (int i = 0; i < 16; ++i) {
      const int x = x0 + i % kTile, y = y0 + i / kTile;
      valid[i] = x < out.width && y < out.height;
      if (valid[i]) cam.direction(x, y, dx[i], dy[i], dz[i]);
      else dx[i] = dy[i] = 0.0f, dz[i] = 1.0f;
    }
    scene_->intersect16(valid, ox, oy, oz, dx, dy, dz, t, tri, nx, ny, nz);

    for (int i = 0; i < 16; ++i) {
      if (!valid[i]) continue;
      const size_t k = out.index(x0 + i % kTile, y0 + i / kTile);
      uint8_t* rgb = &out.rgb[3 * k];
      if (tri[i] < 0) {
        const float up = std::clamp(dz[i], 0.0f, 1.0f);
        const Eigen::Vector3f sky = (1 - up) * config_.sky_horizon + up * config_.sky_zenith;
        for (int c = 0; c < 3; ++c) rgb[c] = to_byte(sky[c]);
        out.depth[k] = kDepthMiss;
        out.region[k] = -1;
        out.object[k] = -1;
        continue;
      }
      const Eigen::Vector3f d(dx[i], dy[i], dz[i]);
      Eigen::Vector3f nrm(nx[i], ny[i], nz[i]);
      if (nrm.dot(d) > 0) nrm = -nrm;  // Embree's normal follows winding; shade the side we see
      const float shade = config_.ambient + config_.diffuse * std::max(0.0f, nrm.dot(light)) +
                          config_.headlight * std::max(0.0f, -nrm.dot(d));
      const Eigen::Vector3f& albedo = tri_albedo_[tri[i]];
      for (int c = 0; c < 3; ++c) {
        const float lin = std::clamp(albedo[c] * shade, 0.0f, 1.0f);
        rgb[c] = to_srgb_[static_cast<int>(lin * (kSrgbLutSize - 1) + 0.5f)];
      }
      out.depth[k] = t[i];
      out.region[k] = tri_region_[tri[i]];
      out.object[k] = tri_object_[tri[i]];
    }
  }
}

}  // namespace toponav::sim
