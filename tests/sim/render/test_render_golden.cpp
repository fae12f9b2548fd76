// Golden images of the lit renderer on the hand-built two-room fixture (tests/sim/render_fixture.h):
// a panorama and a perspective crop compared with reference PNGs in tests/resources/golden/
// by a mean and a max threshold, plus spot checks of depth and ids.
//
// On failure the actual image and a difference image are written to
// <build>/tests/test_output/golden/. After an intended change of the renderer, regenerate the
// references (then look at them before committing) with
//
//     TOPONAV_UPDATE_GOLDEN=1 ctest --test-dir <build> -R Golden
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sim/render/panorama_renderer.h"
#include "tests/sim/render_fixture.h"

namespace toponav::sim {
namespace {

namespace fs = std::filesystem;

// Thresholds, in 8-bit levels per channel. The renderer is deterministic, so on the machine that
// wrote the references the difference is zero; the slack absorbs other compilers and Embree's
// ISA paths moving a silhouette or a tile joint by a pixel.
constexpr double kMaxMeanDiff = 1.0;     // mean |Δ| over all bytes
constexpr int kMaxDiff = 64;             // max |Δ| over pixels away from depth and id edges
constexpr double kMaxShareOver16 = 0.01; // share of pixels with some |Δ| > 16

bool updating() {
  const char* v = std::getenv("TOPONAV_UPDATE_GOLDEN");
  return v && *v && std::string(v) != "0";
}

cv::Mat to_bgr(const RenderOutput& r) {
  cv::Mat m(r.height, r.width, CV_8UC3);
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const uint8_t* p = &r.rgb[3 * r.index(x, y)];
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(p[2], p[1], p[0]);
    }
  return m;
}

/// True when the 3×3 neighbourhood of (x, y) shows one surface: same ids, depth within 5 %.
bool interior(const RenderOutput& r, int x, int y) {
  const size_t c = r.index(x, y);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u < 0 || v < 0 || u >= r.width || v >= r.height) return false;
      const size_t k = r.index(u, v);
      if (r.region[k] != r.region[c] || r.object[k] != r.object[c]) return false;
      if (std::abs(r.depth[k] - r.depth[c]) > 0.05f * std::max(r.depth[c], 0.1f)) return false;
    }
  return true;
}

void expect_matches_golden(const RenderOutput& actual, const std::string& name) {
  const fs::path ref = fs::path(TOPONAV_TEST_RESOURCES) / "golden" / (name + ".png");
  const cv::Mat image = to_bgr(actual);
  if (updating()) {
    fs::create_directories(ref.parent_path());
    ASSERT_TRUE(cv::imwrite(ref.string(), image)) << "cannot write " << ref;
    std::printf("wrote golden image %s\n", ref.c_str());
    return;
  }
  const cv::Mat want = cv::imread(ref.string(), cv::IMREAD_COLOR);
  const fs::path out = fs::path(TOPONAV_TEST_OUTPUT) / "golden";
  auto dump = [&](const cv::Mat& diff) {
    fs::create_directories(out);
    cv::imwrite((out / (name + ".actual.png")).string(), image);
    if (!diff.empty()) cv::imwrite((out / (name + ".diff.png")).string(), diff);
  };
  if (want.empty()) {
    dump({});
    FAIL() << "no reference " << ref << "; generate it with TOPONAV_UPDATE_GOLDEN=1 ctest -R Golden";
  }
  ASSERT_EQ(want.cols, actual.width);
  ASSERT_EQ(want.rows, actual.height);
  cv::Mat diff;
  cv::absdiff(image, want, diff);
  double sum = 0.0;
  int worst = 0, over16 = 0;
  for (int y = 0; y < diff.rows; ++y)
    for (int x = 0; x < diff.cols; ++x) {
      const cv::Vec3b d = diff.at<cv::Vec3b>(y, x);
      const int m = std::max({d[0], d[1], d[2]});
      sum += d[0] + d[1] + d[2];
      over16 += m > 16;
      if (interior(actual, x, y)) worst = std::max(worst, m);
    }
  const double mean = sum / (3.0 * diff.total());
  const double share = static_cast<double>(over16) / static_cast<double>(diff.total());
  const bool ok = mean <= kMaxMeanDiff && worst <= kMaxDiff && share <= kMaxShareOver16;
  if (!ok) dump(diff * 4);
  EXPECT_LE(mean, kMaxMeanDiff) << name << ": mean difference; actual image in " << out;
  EXPECT_LE(worst, kMaxDiff) << name << ": max difference away from edges; actual image in " << out;
  EXPECT_LE(share, kMaxShareOver16) << name << ": share of pixels off by > 16; actual image in " << out;
}

constexpr double kPi = 3.14159265358979323846;

TEST(RenderGolden, BedroomPanoramaLookingThroughTheDoor) {
  const Building b = test::two_room_building();
  const PanoramaRenderer r(b);
  const RenderOutput pano = r.render_panorama(b.nav.viewpoints[0].position.cast<float>(), kPi / 2, 256, 128);
  // Spot checks: the centre looks east through the door at the kitchen's far wall (x = 8.95).
  const size_t c = pano.index(128, 64);
  EXPECT_EQ(pano.region[c], 1);
  EXPECT_EQ(pano.object[c], -1);
  EXPECT_NEAR(pano.depth[c], 6.45f / (std::cos(kPi / 256) * std::cos(kPi / 256)), 2e-3f);
  EXPECT_EQ(pano.region[pano.index(10, 0)], 0);  // the bedroom ceiling, lamp above
  EXPECT_GT(pano.rgb[3 * pano.index(10, 0)], 240);
  expect_matches_golden(pano, "two_rooms_lit_256x128");
}

TEST(RenderGolden, KitchenCropTowardsTheWindow) {
  const Building b = test::two_room_building();
  const PanoramaRenderer r(b);
  // From the kitchen centre, 30° left of north and 10° down: window, fridge, counter.
  const RenderOutput crop = r.render_perspective(b.nav.viewpoints[1].position.cast<float>(), -kPi / 6,
                                                 -kPi / 18, kPi / 2, 160, 120);
  expect_matches_golden(crop, "kitchen_crop_lit_160x120");
}

}  // namespace
}  // namespace toponav::sim
