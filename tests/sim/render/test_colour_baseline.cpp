// The nearest-mean-colour baseline on samples with known answers, and its panorama features.
#include <gtest/gtest.h>

#include "sim/render/colour_baseline.h"
#include "tests/sim/render_fixture.h"

namespace toponav::sim {
namespace {

ColourSample sample(char code, float r, float g, float b) { return {code, {r, g, b}}; }

TEST(ColourBaseline, NearestClassMean) {
  const std::vector<ColourSample> train = {sample('k', 0.9f, 0.1f, 0.1f), sample('k', 0.8f, 0.2f, 0.1f),
                                           sample('b', 0.1f, 0.1f, 0.9f), sample('b', 0.2f, 0.1f, 0.8f)};
  const std::vector<ColourSample> test = {sample('k', 0.7f, 0.2f, 0.2f), sample('b', 0.2f, 0.2f, 0.7f),
                                          sample('b', 0.8f, 0.1f, 0.1f),  // looks like a kitchen
                                          sample('a', 0.5f, 0.5f, 0.5f)}; // never seen in train
  const ColourBaselineResult r = colour_baseline(train, test);
  EXPECT_EQ(r.train_samples, 4);
  EXPECT_EQ(r.test_samples, 4);
  EXPECT_NEAR(r.per_class.at('k').mean.x(), 0.85f, 1e-6f);
  EXPECT_EQ(r.per_class.at('k').correct, 1);
  EXPECT_EQ(r.per_class.at('b').correct, 1);
  EXPECT_EQ(r.per_class.at('a').correct, 0);
  EXPECT_NEAR(r.class_avg_top1, 100.0 * (1.0 + 0.5 + 0.0) / 3.0, 1e-9);
  EXPECT_NEAR(r.top1, 50.0, 1e-9);
}

TEST(ColourBaseline, OneSamplePerLabelledViewpoint) {
  const Building b = test::two_room_building();
  ColourSampleConfig cfg;
  cfg.width = 32;
  cfg.height = 16;
  const std::vector<ColourSample> s = colour_samples(b, cfg);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].code, 'b');
  EXPECT_EQ(s[1].code, 'k');
  for (const ColourSample& x : s) {
    EXPECT_GT(x.mean.minCoeff(), 0.05f);
    EXPECT_LT(x.mean.maxCoeff(), 0.95f);
  }
}

}  // namespace
}  // namespace toponav::sim
