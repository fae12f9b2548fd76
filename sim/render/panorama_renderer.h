#pragma once
/// @file
/// @brief Ray-cast rendering of a building mesh: equirectangular panoramas and perspective crops
/// with RGB, depth and per-pixel region / object ids (MatterSim heading/elevation conventions).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/building.h"
#include "sim/render/materials.h"
#include "sim/render/sky.h"

namespace toponav::sim {

class RayScene;
class RoomLights;

/// @brief Depth written for a pixel whose ray hits nothing (MatterSim marks missing depth by 0).
inline constexpr float kDepthMiss = 0.0f;

/// @brief Unit direction of a view ray in the world frame (z-up), MatterSim convention.
/// heading 0 looks along +y and grows clockwise seen from above (heading π/2 looks along +x);
/// elevation is up positive.
/// @param heading radians
/// @param elevation radians
Eigen::Vector3f view_direction(double heading, double elevation);

/// @brief Direction of the centre of pixel (x, y) of a width × height equirectangular panorama
/// whose centre column looks at `heading`.
///
/// Column x covers relative heading ((x + 0.5) / width) · 2π − π, row y elevation
/// π/2 − (y + 0.5) / height · π (row 0 looks up). A non-zero `elevation` pitches the whole
/// sphere about the camera's right axis, so the image centre looks at (heading, elevation);
/// for elevation 0 the formulas above hold exactly.
/// @param heading radians
/// @param elevation radians
Eigen::Vector3f panorama_direction(int x, int y, int width, int height, double heading,
                                   double elevation = 0.0);

/// @brief Direction of the centre of pixel (x, y) of a pinhole image looking at
/// (heading, elevation) with vertical field of view `vfov` (square pixels; x grows to the
/// right = clockwise, y grows downwards).
/// @param heading radians
/// @param elevation radians
/// @param vfov radians, in (0, π)
Eigen::Vector3f perspective_direction(int x, int y, int width, int height, double heading,
                                      double elevation, double vfov);

/// @brief How a PanoramaRenderer colours its hits.
enum class Shading {
  kLit,    //!< room lights, sun through windows, traced shadows, cheap AO, tone mapping (default)
  kPlain,  //!< Lambert with an unshadowed directional light, ambient and headlight terms
  kNone,   //!< no colour (rgb is zeros): depth and ids only, the primary-ray pass alone
};

/// @brief Settings of the lit mode (Shading::kLit). Irradiances are multiples of what a white
/// surface needs to look white; the sum is tone mapped with a soft shoulder.
struct LitConfig {
  float ambient = 0.20f;     //!< everywhere (sky and bounce light), times the AO term
  float room_light = 1.7f;   //!< a region's ceiling light, straight below it, within its reach
  float sun = 2.2f;          //!< direct sun; shadowed, so indoors it enters through windows only
  float headlight = 0.10f;   //!< light at the camera, so surfaces facing the viewer read
  float ao = 0.45f;          //!< depth of the corner and contact darkening, 0..1 (0 = off)
  float light_drop = 0.30f;  //!< m: a region's light hangs this far under its box top
  bool shadows = true;       //!< trace shadow rays (off: room lights unshadowed, no sun indoors)
};

/// @brief Shading and threading settings of a PanoramaRenderer (checked in its constructor).
struct RenderConfig {
  int threads = 2;                   //!< threads per render, the calling thread included; >= 1
  Shading shading = Shading::kLit;
  bool textures = true;              //!< image textures and procedural patterns (off: flat albedo)
  Eigen::Vector3f light_direction{0.35f, -0.55f, 0.76f};  //!< towards the sun, world frame; normalised
  float ambient = 0.22f;             //!< plain: constant term, fraction of albedo
  float diffuse = 0.60f;             //!< plain: weight of the directional light (Lambert)
  float headlight = 0.30f;           //!< plain: weight of a light at the camera, so walls facing it read
  LitConfig lit;                     //!< lit mode
  Eigen::Vector3f sky_horizon{0.80f, 0.88f, 0.96f};  //!< sRGB 0..1 at elevation 0
  Eigen::Vector3f sky_zenith{0.45f, 0.65f, 0.92f};   //!< sRGB 0..1 straight up
  Eigen::Vector3f ground{0.42f, 0.50f, 0.30f};       //!< sRGB 0..1 of the lawn seen below the horizon
  float clouds = 0.6f;               //!< cloud cover 0..1
};

/// @brief One rendered image. Buffers are row-major, top row first, width × height entries
/// (rgb: three bytes per pixel in R, G, B order). A caller converts to cv::Mat itself, so this
/// header stays free of OpenCV.
struct RenderOutput {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;    //!< sRGB, 8 bit, 3 per pixel (R, G, B); sky or ground on a miss
  std::vector<float> depth;    //!< m along the ray (not z-depth); kDepthMiss (0) on a miss
  std::vector<int> region;     //!< region index of the hit triangle; -1 on a miss or none
  std::vector<int> object;     //!< object id of the hit triangle; -1 on a miss or structure

  size_t index(int x, int y) const { return static_cast<size_t>(y) * width + x; }
};

/// @brief Renders a building's mesh by Embree ray casting: primary rays in 4×4 packets, tiles
/// shared among std::threads, shading per Shading (docs/rendering.md). Surfaces take their
/// colour from image textures (Material::texture through TextureStore) or procedural patterns
/// (sim/materials.h). Thread-safe and deterministic: the same inputs give the same bytes
/// whatever the thread count.
///
/// Copies what it needs from the building; the building may be destroyed afterwards.
class PanoramaRenderer {
 public:
  /// @throws Error if the building has no mesh ("no mesh: graph-only building"), the mesh's
  /// per-triangle arrays are inconsistent, or the config is invalid.
  explicit PanoramaRenderer(const Building& building, RenderConfig config = {});
  ~PanoramaRenderer();
  PanoramaRenderer(const PanoramaRenderer&) = delete;
  PanoramaRenderer& operator=(const PanoramaRenderer&) = delete;

  /// @brief Equirectangular panorama from `position` (see panorama_direction for the pixel
  /// layout; MatterSim panoramas are level, so elevation usually stays 0).
  /// @param position camera centre, world frame, m
  /// @param heading radians, the centre column's heading
  /// @param elevation radians, pitch of the whole sphere
  /// @throws Error if width or height is outside [1, 16384]
  RenderOutput render_panorama(const Eigen::Vector3f& position, double heading, int width,
                               int height, double elevation = 0.0) const;
  /// @brief As render_panorama, into `out`, reusing its buffers: a loop rendering one view after
  /// another then allocates nothing (fresh megabyte buffers cost page faults on every call).
  void render_panorama_into(RenderOutput& out, const Eigen::Vector3f& position, double heading,
                            int width, int height, double elevation = 0.0) const;

  /// @brief Pinhole crop looking at (heading, elevation) (see perspective_direction).
  /// @param vfov vertical field of view, radians, in (0, π)
  /// @throws Error on a size outside [1, 16384] or vfov outside (0, π)
  RenderOutput render_perspective(const Eigen::Vector3f& position, double heading,
                                  double elevation, double vfov, int width, int height) const;

  const RenderConfig& config() const { return config_; }
  /// @brief Triangles in the building's mesh (flat arrays).
  size_t num_triangles() const { return tris_.size(); }
  /// @brief The Embree scene the renderer traces (for benchmarks against raw packet queries).
  const RayScene& scene() const { return *scene_; }

 private:
  struct Camera;
  struct Surface;
  struct MaterialInfo;
  void render(const Eigen::Vector3f& position, const Camera& camera, RenderOutput& out) const;
  void render_tile_row(const Eigen::Vector3f& position, const Camera& camera, int y0,
                       RenderOutput& out) const;
  Eigen::Vector3f surface_albedo(const Surface& s) const;
  Eigen::Vector3f lit_radiance(const Surface& s, const Eigen::Vector3f& albedo) const;

  const RenderConfig config_;
  std::unique_ptr<RayScene> scene_;
  std::unique_ptr<RoomLights> lights_;       //!< lit mode only
  /// What a hit needs of its triangle, in one 16-byte record: one cache miss per hit, not four.
  struct TriInfo {
    int region, object, material;
    uint32_t variant;  //!< index into variants_ (region × material)
  };
  std::vector<MaterialInfo> materials_;
  std::vector<TriInfo> tris_;
  std::vector<PatternVariant> variants_;
  std::vector<std::array<Eigen::Vector2f, 3>> tri_uv_;  //!< UVs of each triangle's corners; empty untextured
  bool textured_ = false;                    //!< some material resolved to an image texture
  std::shared_ptr<TextureStore> textures_;   //!< the mesh's store (owns the images materials_ point to)
  SkyParams sky_;
  float scene_extent_ = 1.0f;                //!< m: bounding-box diagonal (sun ray length)
  std::vector<uint8_t> to_srgb_;             //!< linear [0,1] → sRGB byte lookup table (plain)
  std::vector<uint8_t> tone_;                //!< linear [0, kToneMax] → tone-mapped sRGB byte (lit)
  std::vector<float> srgb_to_linear_;        //!< texture byte → linear
};

}  // namespace toponav::sim
