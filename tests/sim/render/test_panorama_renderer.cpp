// PanoramaRenderer against a brute-force Möller–Trumbore reference, plus the MatterSim heading
// conventions on a hand-built room.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "sim/error.h"
#include "sim/render/panorama_renderer.h"
#include "sim/ray_scene.h"
#include "tests/sim/render_fixture.h"

namespace toponav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3f kCamera(0.0f, 0.0f, 1.5f);

Box box(double x0, double y0, double z0, double x1, double y1, double z1) {
  Box b;
  b.min = {x0, y0, z0};
  b.max = {x1, y1, z1};
  return b;
}

/// An 8 × 6 × 3 m room (region 0) centred on the camera's xy, with three objects at eye height:
/// object 1 (region 1) along +x, object 2 (region 2) along +y, object 3 (region 3) along −x.
Building room_building() {
  Building b;
  b.id = "test_room";
  TriangleMesh m;
  const int wall = m.material("wall", {0.8f, 0.8f, 0.75f});
  const int red = m.material("red", {0.8f, 0.1f, 0.1f});
  const int green = m.material("green", {0.1f, 0.7f, 0.1f});
  const int blue = m.material("blue", {0.1f, 0.2f, 0.8f});
  const Eigen::Vector3f a(-4, -3, 0), c(4, 3, 3);
  auto v = [&](int x, int y, int z) {
    return Eigen::Vector3f(x ? c.x() : a.x(), y ? c.y() : a.y(), z ? c.z() : a.z());
  };
  // Inward-facing walls, floor and ceiling.
  m.add_quad(v(0, 0, 0), v(1, 0, 0), v(1, 1, 0), v(0, 1, 0), 0, -1, wall);  // floor
  m.add_quad(v(0, 0, 1), v(0, 1, 1), v(1, 1, 1), v(1, 0, 1), 0, -1, wall);  // ceiling
  m.add_quad(v(0, 0, 0), v(0, 0, 1), v(1, 0, 1), v(1, 0, 0), 0, -1, wall);  // y = −3
  m.add_quad(v(0, 1, 0), v(1, 1, 0), v(1, 1, 1), v(0, 1, 1), 0, -1, wall);  // y = +3
  m.add_quad(v(0, 0, 0), v(0, 1, 0), v(0, 1, 1), v(0, 0, 1), 0, -1, wall);  // x = −4
  m.add_quad(v(1, 0, 0), v(1, 0, 1), v(1, 1, 1), v(1, 1, 0), 0, -1, wall);  // x = +4
  m.add_box(box(2.8, -0.4, 1.1, 3.6, 0.4, 1.9), 1, 1, red);
  m.add_box(box(-0.4, 1.8, 1.1, 0.4, 2.6, 1.9), 2, 2, green);
  m.add_box(box(-3.6, -0.3, 0.0, -3.0, 0.3, 2.2), 3, 3, blue);
  b.mesh = std::move(m);
  return b;
}

struct RefHit {
  float t = std::numeric_limits<float>::infinity();
  int tri = -1;
};

/// Closest hit over every triangle (Möller–Trumbore, double precision, both faces).
RefHit brute_force(const TriangleMesh& m, const Eigen::Vector3f& of, const Eigen::Vector3f& df) {
  const Eigen::Vector3d o = of.cast<double>(), d = df.cast<double>();
  RefHit best;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    const Eigen::Vector3d p0 = m.vertices[m.triangles[i][0]].cast<double>();
    const Eigen::Vector3d e1 = m.vertices[m.triangles[i][1]].cast<double>() - p0;
    const Eigen::Vector3d e2 = m.vertices[m.triangles[i][2]].cast<double>() - p0;
    const Eigen::Vector3d pv = d.cross(e2);
    const double det = e1.dot(pv);
    if (std::abs(det) < 1e-12) continue;
    const Eigen::Vector3d tv = o - p0;
    const double u = tv.dot(pv) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d qv = tv.cross(e1);
    const double v = d.dot(qv) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(qv) / det;
    if (t > 0 && t < best.t) best = {static_cast<float>(t), static_cast<int>(i)};
  }
  return best;
}

void expect_matches_reference(const Building& b, int w, int h, double heading) {
  const PanoramaRenderer r(b);
  const RenderOutput out = r.render_panorama(kCamera, heading, w, h);
  ASSERT_EQ(out.width, w);
  ASSERT_EQ(out.height, h);
  int mismatches = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const RefHit ref = brute_force(*b.mesh, kCamera, panorama_direction(x, y, w, h, heading));
      const size_t k = out.index(x, y);
      ASSERT_GE(ref.tri, 0) << "the closed room leaves no miss at " << x << "," << y;
      const bool same = std::abs(out.depth[k] - ref.t) <= 1e-3f * ref.t &&
                        out.region[k] == b.mesh->tri_region[ref.tri] &&
                        out.object[k] == b.mesh->tri_object[ref.tri];
      mismatches += !same;
    }
  // Rays through a shared edge may pick either triangle (or, at box silhouettes, either
  // surface); such rays are a tiny share.
  EXPECT_LE(mismatches, w * h / 200) << mismatches << " of " << w * h << " pixels differ";
}

/// Mean column of the pixels showing `object` in the middle row band.
double mean_column(const RenderOutput& out, int object) {
  double sum = 0;
  int n = 0;
  for (int y = out.height / 2 - 1; y <= out.height / 2; ++y)
    for (int x = 0; x < out.width; ++x)
      if (out.object[out.index(x, y)] == object) sum += x, ++n;
  return n ? sum / n : -1.0;
}

TEST(ViewDirection, FollowsMatterSim) {
  EXPECT_TRUE(view_direction(0, 0).isApprox(Eigen::Vector3f(0, 1, 0), 1e-6f));
  EXPECT_TRUE(view_direction(kPi / 2, 0).isApprox(Eigen::Vector3f(1, 0, 0), 1e-6f));
  EXPECT_TRUE(view_direction(kPi, 0).isApprox(Eigen::Vector3f(0, -1, 0), 1e-6f));
  EXPECT_TRUE(view_direction(-kPi / 2, 0).isApprox(Eigen::Vector3f(-1, 0, 0), 1e-6f));
  EXPECT_TRUE(view_direction(0.3, kPi / 2).isApprox(Eigen::Vector3f(0, 0, 1), 1e-6f));
  EXPECT_TRUE(view_direction(0, kPi / 4).isApprox(Eigen::Vector3f(0, 1, 1).normalized(), 1e-6f));
}

TEST(ViewDirection, PanoramaPixelsFollowTheConvention) {
  const int w = 64, h = 32;
  for (double heading : {0.0, 0.7, -2.0}) {
    for (int x : {0, 13, 32, 47, 63})
      for (int y : {0, 9, 16, 31}) {
        const double rel = (x + 0.5) / w * 2 * kPi - kPi;
        const double elev = kPi / 2 - (y + 0.5) / h * kPi;
        EXPECT_TRUE(panorama_direction(x, y, w, h, heading)
                        .isApprox(view_direction(heading + rel, elev), 1e-5f))
            << x << "," << y << " heading " << heading;
      }
  }
  // Turning right (clockwise from above) moves towards higher columns.
  const Eigen::Vector3f left = panorama_direction(31, 16, w, h, 0), right = panorama_direction(33, 16, w, h, 0);
  EXPECT_LT(left.x(), 0);
  EXPECT_GT(right.x(), 0);
  EXPECT_GT(panorama_direction(10, 0, w, h, 0).z(), 0.99f);  // top row looks up
}

TEST(ViewDirection, PitchedPanoramaAndCropCentreLookAtHeadingElevation) {
  const Eigen::Vector3f want = view_direction(1.0, 0.3);
  // 65 × 33 has a true centre pixel.
  EXPECT_TRUE(panorama_direction(32, 16, 65, 33, 1.0, 0.3).isApprox(want, 1e-5f));
  EXPECT_TRUE(perspective_direction(32, 16, 65, 33, 1.0, 0.3, 1.0).isApprox(want, 1e-5f));
  // Right in the image is clockwise (heading grows).
  const Eigen::Vector3f r = perspective_direction(64, 16, 65, 33, 0.0, 0.0, 1.0);
  EXPECT_GT(r.x(), 0.3f);
}

TEST(PanoramaRenderer, MatchesBruteForceReference) {
  const Building b = room_building();
  expect_matches_reference(b, 64, 32, 0.0);
  expect_matches_reference(b, 64, 32, 1.234);
  expect_matches_reference(b, 30, 15, -0.5);  // sizes that leave partial 4×4 tiles
}

TEST(PanoramaRenderer, ObjectsLandInTheirHeadingColumns) {
  const Building b = room_building();
  const PanoramaRenderer r(b);
  const int w = 64, h = 32;
  // A direction at relative heading a lies on column (a + π) / 2π · W − 0.5.
  const RenderOutput at0 = r.render_panorama(kCamera, 0.0, w, h);
  EXPECT_NEAR(mean_column(at0, 1), 3.0 * w / 4 - 0.5, 0.6);  // +x = heading 90°, to the right
  EXPECT_NEAR(mean_column(at0, 2), w / 2.0 - 0.5, 0.6);      // +y = heading 0, centre
  EXPECT_NEAR(mean_column(at0, 3), w / 4.0 - 0.5, 0.6);      // −x = heading −90°, to the left
  EXPECT_EQ(at0.object[at0.index(3 * w / 4, h / 2)], 1);
  EXPECT_EQ(at0.region[at0.index(3 * w / 4, h / 2)], 1);

  const RenderOutput at90 = r.render_panorama(kCamera, kPi / 2, w, h);
  EXPECT_NEAR(mean_column(at90, 1), w / 2.0 - 0.5, 0.6);
  EXPECT_EQ(at90.object[at90.index(w / 2, h / 2)], 1);
  EXPECT_NEAR(at90.depth[at90.index(w / 2, h / 2)], 2.8f / std::cos(kPi / h), 0.02f);

  const RenderOutput crop = r.render_perspective(kCamera, kPi / 2, 0.0, kPi / 3, 33, 33);
  EXPECT_EQ(crop.object[crop.index(16, 16)], 1);
  EXPECT_NEAR(crop.depth[crop.index(16, 16)], 2.8f, 1e-3f);
}

TEST(PanoramaRenderer, SkyOnMiss) {
  Building b;
  b.id = "open_floor";
  TriangleMesh m;
  const int grass = m.material("grass", {0.2f, 0.5f, 0.2f});
  m.add_quad({-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0}, 7, -1, grass);
  b.mesh = std::move(m);
  const PanoramaRenderer r(b);
  const RenderOutput out = r.render_panorama(kCamera, 0.0, 32, 16);
  for (int x = 0; x < 32; ++x) {
    const size_t top = out.index(x, 0), bottom = out.index(x, 15);
    EXPECT_EQ(out.depth[top], kDepthMiss);
    EXPECT_EQ(out.region[top], -1);
    EXPECT_EQ(out.object[top], -1);
    EXPECT_GT(out.rgb[3 * top + 2], out.rgb[3 * top + 0]);  // bluish
    EXPECT_GT(out.depth[bottom], 1.5f);
    EXPECT_EQ(out.region[bottom], 7);
    EXPECT_EQ(out.object[bottom], -1);
  }
  // Towards the zenith the gradient deepens.
  const RenderConfig c;
  EXPECT_NEAR(out.rgb[3 * out.index(0, 0)], 255 * c.sky_zenith.x(), 3.0);
}

TEST(PanoramaRenderer, SameBytesWhateverTheThreadCount) {
  const Building b = room_building();
  RenderConfig one, three;
  one.threads = 1;
  three.threads = 3;
  const RenderOutput a = PanoramaRenderer(b, one).render_panorama(kCamera, 0.4, 70, 35);
  const RenderOutput c = PanoramaRenderer(b, three).render_panorama(kCamera, 0.4, 70, 35);
  EXPECT_EQ(a.rgb, c.rgb);
  EXPECT_EQ(a.depth, c.depth);
  EXPECT_EQ(a.region, c.region);
  EXPECT_EQ(a.object, c.object);
}

TEST(PanoramaRenderer, WallsFacingTheLightAreBrighter) {
  // Plain mode: an unshadowed directional light. (Lit mode shadows the sun, and this closed box
  // has no window for it to come through.)
  const Building b = room_building();
  RenderConfig plain;
  plain.shading = Shading::kPlain;
  const PanoramaRenderer r(b, plain);
  const RenderOutput out = r.render_panorama(kCamera, 0.0, 64, 32);
  // The default light comes from +x −y above: the x = −4 wall (normal +x, seen from column 12
  // at relative heading −110°) is lit, the x = +4 wall (normal −x, column 52 at +115°) is not.
  // Row 13 looks 14° up: past the objects, below the ceiling.
  const int y = 13;
  ASSERT_EQ(out.object[out.index(12, y)], -1);
  ASSERT_EQ(out.object[out.index(52, y)], -1);
  EXPECT_GT(out.rgb[3 * out.index(12, y)], out.rgb[3 * out.index(52, y)] + 20);
}

TEST(PanoramaRenderer, RejectsGraphOnlyBuildingsAndBadInput) {
  Building graph_only;
  graph_only.id = "g";
  try {
    PanoramaRenderer r(graph_only);
    FAIL() << "expected sim::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no mesh: graph-only building"), std::string::npos);
  }
  RenderConfig bad;
  bad.threads = 0;
  EXPECT_THROW(PanoramaRenderer(room_building(), bad), Error);
  const PanoramaRenderer r(room_building());
  EXPECT_THROW(r.render_panorama(kCamera, 0, 0, 16), Error);
  EXPECT_THROW(r.render_perspective(kCamera, 0, 0, 0.0, 16, 16), Error);
  // a non-finite or overflowing pose is refused before any ray reaches Embree
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(r.render_panorama(kCamera, nan, 16, 8), Error);
  EXPECT_THROW(r.render_panorama(kCamera, inf, 16, 8), Error);
  EXPECT_THROW(r.render_panorama(kCamera, 0.0, 16, 8, nan), Error);
  EXPECT_THROW(r.render_perspective(kCamera, nan, 0.0, 1.0, 16, 16), Error);
  EXPECT_THROW(r.render_panorama(Eigen::Vector3f(std::numeric_limits<float>::infinity(), 0.f, 1.5f), 0.0, 16, 8), Error);
  EXPECT_THROW(r.render_panorama(Eigen::Vector3f(1e30f, 0.f, 1.5f), 0.0, 16, 8), Error);

  Building broken = room_building();
  broken.mesh->tri_material[3] = 99;
  EXPECT_THROW(PanoramaRenderer{broken}, Error);
}

// --- Lit mode -------------------------------------------------------------------------------

/// Heading and elevation (radians) from `from` towards `to`.
std::pair<double, double> aim(const Eigen::Vector3f& from, const Eigen::Vector3f& to) {
  const Eigen::Vector3f d = to - from;
  return {std::atan2(d.x(), d.y()), std::atan2(d.z(), std::hypot(d.x(), d.y()))};
}

/// The centre pixel of a narrow crop looking from `from` at `to`.
struct Probe {
  int r = 0, g = 0, b = 0;
  float depth = 0;
  int region = -1, object = -1;
  int sum() const { return r + g + b; }
};
Probe probe(const PanoramaRenderer& renderer, const Eigen::Vector3f& from, const Eigen::Vector3f& to) {
  const auto [h, e] = aim(from, to);
  const RenderOutput o = renderer.render_perspective(from, h, e, 0.02, 9, 9);
  const size_t k = o.index(4, 4);
  return {o.rgb[3 * k], o.rgb[3 * k + 1], o.rgb[3 * k + 2], o.depth[k], o.region[k], o.object[k]};
}

const Eigen::Vector3f kBedroomCam(2.5f, 2.0f, 1.5f);

TEST(PanoramaRendererLit, SameBytesWhateverTheThreadCount) {
  const Building b = test::two_room_building();
  RenderConfig one, two;
  one.threads = 1;
  two.threads = 2;
  const RenderOutput a = PanoramaRenderer(b, one).render_panorama(kBedroomCam, 0.4, 130, 65);
  const RenderOutput c = PanoramaRenderer(b, two).render_panorama(kBedroomCam, 0.4, 130, 65);
  EXPECT_EQ(a.rgb, c.rgb);
  EXPECT_EQ(a.depth, c.depth);
}

TEST(PanoramaRendererLit, DepthAndIdsDoNotDependOnShading) {
  const Building b = test::two_room_building();
  RenderConfig none, plain;
  none.shading = Shading::kNone;
  plain.shading = Shading::kPlain;
  const RenderOutput lit = PanoramaRenderer(b).render_panorama(kBedroomCam, 0.0, 96, 48);
  const RenderOutput ids = PanoramaRenderer(b, none).render_panorama(kBedroomCam, 0.0, 96, 48);
  const RenderOutput pl = PanoramaRenderer(b, plain).render_panorama(kBedroomCam, 0.0, 96, 48);
  EXPECT_EQ(lit.depth, ids.depth);
  EXPECT_EQ(lit.region, ids.region);
  EXPECT_EQ(lit.object, ids.object);
  EXPECT_EQ(lit.depth, pl.depth);
  EXPECT_TRUE(std::all_of(ids.rgb.begin(), ids.rgb.end(), [](uint8_t c) { return c == 0; }));
  EXPECT_NE(lit.rgb, pl.rgb);
}

TEST(PanoramaRendererLit, FurnitureShadowsTheRoomLight) {
  // One 6 × 4 m room with a floating table top; its light is a line x ∈ [2, 4] at z = 2.4.
  Building b;
  b.id = "shadow_room";
  TriangleMesh m;
  const int wall = m.material("paint_white", {0.8f, 0.8f, 0.8f});
  const int top = m.material("obj_table", {0.6f, 0.5f, 0.4f});
  test::add_wall(m, 0, 0, 0, 4, 0, 2.7f, {}, +1, 0, wall);
  test::add_wall(m, 0, 6, 0, 4, 0, 2.7f, {}, -1, 0, wall);
  test::add_wall(m, 1, 0, 0, 6, 0, 2.7f, {}, +1, 0, wall);
  test::add_wall(m, 1, 4, 0, 6, 0, 2.7f, {}, -1, 0, wall);
  m.add_quad({0, 0, 0}, {6, 0, 0}, {6, 4, 0}, {0, 4, 0}, 0, -1, wall);
  m.add_quad({0, 0, 2.7f}, {0, 4, 2.7f}, {6, 4, 2.7f}, {6, 0, 2.7f}, 0, -1, wall);
  m.add_box(test::make_box(1, 1, 0.7, 2, 2, 0.75), 0, 0, top);
  b.mesh = std::move(m);
  b.regions.push_back({0, 'l', 0, test::make_box(0, 0, 0, 6, 4, 2.7)});
  RenderConfig on, off;
  on.lit.sun = off.lit.sun = 0.0f;
  off.lit.shadows = false;
  const Eigen::Vector3f cam(4.5f, 3.0f, 1.5f);
  const Probe under = probe(PanoramaRenderer(b, on), cam, {1.5f, 1.5f, 0.0f});
  const Probe open = probe(PanoramaRenderer(b, off), cam, {1.5f, 1.5f, 0.0f});
  ASSERT_EQ(under.object, -1);
  ASSERT_EQ(under.region, 0);
  EXPECT_LT(under.sum(), 0.75 * open.sum()) << under.sum() << " vs " << open.sum();
  // Far from the table the floor is lit either way: culled and traced rays agree.
  const Probe far_on = probe(PanoramaRenderer(b, on), cam, {5.0f, 1.0f, 0.0f});
  const Probe far_off = probe(PanoramaRenderer(b, off), cam, {5.0f, 1.0f, 0.0f});
  EXPECT_EQ(far_on.sum(), far_off.sum());
  // Shadows only take light away.
  const RenderOutput a = PanoramaRenderer(b, on).render_panorama(cam, 0.0, 128, 64);
  const RenderOutput c = PanoramaRenderer(b, off).render_panorama(cam, 0.0, 128, 64);
  int darker = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    EXPECT_LE(a.rgb[i], c.rgb[i]) << "byte " << i;
    darker += a.rgb[i] + 8 < c.rgb[i];
  }
  EXPECT_GT(darker, 50);
}

TEST(PanoramaRendererLit, SunComesInThroughTheWindow) {
  const Building b = test::two_room_building();
  RenderConfig sunny, dull;
  dull.lit.sun = 0.0f;
  const PanoramaRenderer rs(b, sunny), rd(b, dull);
  // The default sun (up, towards −y and +x) leaves the bedroom through its south window from
  // floor points around (1.7, 1.05).
  const Eigen::Vector3f patch(1.7f, 1.05f, 0.0f), shade(4.0f, 3.0f, 0.0f);
  const Probe lit = probe(rs, kBedroomCam, patch), unlit = probe(rd, kBedroomCam, patch);
  ASSERT_EQ(lit.region, 0);
  EXPECT_GT(lit.sum(), unlit.sum() + 120);
  const Probe a = probe(rs, kBedroomCam, shade), c = probe(rd, kBedroomCam, shade);
  EXPECT_EQ(a.sum(), c.sum());  // the solid ceiling keeps the sun off the rest of the floor
}

TEST(PanoramaRendererLit, WindowsShowSkyAboveAndGroundBelowTheHorizon) {
  const Building b = test::two_room_building();
  const PanoramaRenderer r(b);
  const Probe sky = probe(r, kBedroomCam, {2.35f, 0.05f, 1.9f});
  EXPECT_EQ(sky.depth, kDepthMiss);
  EXPECT_EQ(sky.region, -1);
  EXPECT_GT(sky.b, sky.r);
  const Probe ground = probe(r, kBedroomCam, {2.35f, 0.05f, 0.95f});
  EXPECT_EQ(ground.depth, kDepthMiss);
  EXPECT_GT(ground.g, ground.b);  // grass, not sky
}

TEST(PanoramaRendererLit, TheLampShowsOnTheCeiling) {
  const Building b = test::two_room_building();
  const Probe up = probe(PanoramaRenderer(b), kBedroomCam, {2.5f, 2.0f, 2.7f});
  EXPECT_EQ(up.region, 0);
  EXPECT_GT(up.r, 240);
  EXPECT_GT(up.b, 220);
}

TEST(PanoramaRendererLit, ImageTexturesFollowTheUvs) {
  // A 2 × 2 texture (red, green / blue, white) on a 1 m quad facing the camera.
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "renderer";
  fs::create_directories(dir);
  const fs::path png = dir / "checker.png";
  cv::Mat img(2, 2, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = {0, 0, 255};
  img.at<cv::Vec3b>(0, 1) = {0, 255, 0};
  img.at<cv::Vec3b>(1, 0) = {255, 0, 0};
  img.at<cv::Vec3b>(1, 1) = {255, 255, 255};
  ASSERT_TRUE(cv::imwrite(png.string(), img));
  Building b;
  b.id = "textured";
  TriangleMesh m;
  const int mat = m.material("picture", {1, 1, 1});
  m.materials[mat].texture = fs::absolute(png).string();
  m.add_quad({-0.5f, 2, 0.5f}, {0.5f, 2, 0.5f}, {0.5f, 2, 1.5f}, {-0.5f, 2, 1.5f}, 0, -1, mat);
  b.mesh = std::move(m);
  RenderConfig plain;
  plain.shading = Shading::kPlain;
  plain.ambient = 1.0f;
  plain.diffuse = plain.headlight = 0.0f;
  const PanoramaRenderer r(b, plain);
  const Eigen::Vector3f cam(0, 0, 1);
  const Probe red = probe(r, cam, {-0.25f, 2, 1.25f}), green = probe(r, cam, {0.25f, 2, 1.25f});
  const Probe blue = probe(r, cam, {-0.25f, 2, 0.75f});
  EXPECT_GT(red.r, 200);
  EXPECT_LT(red.g, 60);
  EXPECT_GT(green.g, 200);
  EXPECT_LT(green.r, 60);
  EXPECT_GT(blue.b, 200);
  EXPECT_LT(blue.r, 60);
  RenderConfig flat = plain;
  flat.textures = false;
  const Probe white = probe(PanoramaRenderer(b, flat), cam, {-0.25f, 2, 1.25f});
  EXPECT_GT(white.g, 240);
}

TEST(PanoramaRendererLit, RejectsBadLitSettings) {
  RenderConfig bad;
  bad.lit.ao = 1.5f;
  EXPECT_THROW(PanoramaRenderer(room_building(), bad), Error);
  RenderConfig neg;
  neg.lit.sun = -1.0f;
  EXPECT_THROW(PanoramaRenderer(room_building(), neg), Error);
}

}  // namespace
}  // namespace toponav::sim
