// Region-type colours are distinct, id colours stable.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "sim/region_codes.h"
#include "ui/palette.h"

namespace toponav::ui {
namespace {

double distance(Rgb a, Rgb b) {
  return std::sqrt(std::pow(a.r - b.r, 2) + std::pow(a.g - b.g, 2) + std::pow(a.b - b.b, 2));
}

TEST(Palette, RegionCodesHaveDistinctColours) {
  for (size_t i = 0; i < sim::kRegionCodes.size(); ++i) {
    const Rgb a = region_code_color(sim::kRegionCodes[i].code);
    EXPECT_NE(a, kUnknownColor) << sim::kRegionCodes[i].code;
    for (size_t j = i + 1; j < sim::kRegionCodes.size(); ++j)
      EXPECT_GT(distance(a, region_code_color(sim::kRegionCodes[j].code)), 30.0)
          << sim::kRegionCodes[i].code << " vs " << sim::kRegionCodes[j].code;
  }
  EXPECT_EQ(region_code_color(0), kUnknownColor);
  EXPECT_EQ(region_code_color('q'), kUnknownColor);
}

TEST(Palette, IdColoursAreStableAndNoneIsBlack) {
  EXPECT_EQ(id_color(-1), (Rgb{0, 0, 0}));
  EXPECT_EQ(id_color(17), id_color(17));
  std::set<std::tuple<int, int, int>> seen;
  for (int id = 0; id < 10; ++id) {
    const Rgb c = id_color(id);
    EXPECT_NE(c, (Rgb{0, 0, 0}));
    seen.insert({c.r, c.g, c.b});
    if (id > 0) {
      EXPECT_GT(distance(c, id_color(id - 1)), 60.0) << id;
    }
  }
  EXPECT_EQ(seen.size(), 10u);
}

TEST(Palette, TextColourContrasts) {
  EXPECT_EQ(text_color_on({250, 250, 250}), (Rgb{0, 0, 0}));
  EXPECT_EQ(text_color_on({20, 20, 60}), (Rgb{255, 255, 255}));
}

}  // namespace
}  // namespace toponav::ui
