// app/same_room_eval: pairs are drawn from the folder of each building of the panorama set, even
// when the set holds fewer buildings than the folders given (render_panorama_set skips
// graph-only ones, so its k-th building need not be the k-th folder).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/perception.h"
#include "engine/room_classifier_data.h"
#include "engine/same_room_eval.h"
#include "engine/view_data.h"
#include "engine/view_features.h"
#include "sim/building_io.h"
#include "sim/simulator.h"
#include "tests/app/cli_run.h"

namespace fs = std::filesystem;
using namespace toponav;

namespace {
models::RoomClassifier tiny_classifier() {
  models::RoomClassifierConfig rc;
  rc.width = 32;
  rc.height = 16;
  rc.channels = {4, 8};
  return models::RoomClassifier(rc, 0);
}

/// `count` generated train buildings (seed `seed`) in a fresh TOPONAV_TEST_OUTPUT/<name>/b.
std::vector<fs::path> generated(const std::string& name, int count, int seed) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / name;
  fs::remove_all(dir);
  const std::string gen = "gen --split train --count " + std::to_string(count) + " --seed " + std::to_string(seed) + " --quiet --out ";
  EXPECT_EQ(test::run_toponav(name, gen + (dir / "b").string()).code, 0);
  return sim::list_building_folders(dir / "b");
}

engine::PanoramaSetConfig tiny_set_config() {  // renders at 64x32, filtered to the classifier's 32x16
  engine::PanoramaSetConfig pc;
  pc.sizes = {{32, 16}};
  pc.render_width = 64;
  pc.render_height = 32;
  return pc;
}
}  // namespace

TEST(SameRoomEval, PairsComeFromEachSetBuildingsOwnFolder) {
  const std::vector<fs::path> dirs = generated("same_room_eval", 2, 0);
  ASSERT_EQ(dirs.size(), 2u);
  const models::RoomClassifier cnn = tiny_classifier();
  const engine::PanoramaSetConfig pc = tiny_set_config();
  const engine::PanoramaSet ps = engine::render_panorama_set({dirs[1]}, pc);  // the second building only
  ASSERT_EQ(ps.building_ids.size(), 1u);
  int used = 0;
  models::PairSet pairs;
  ASSERT_NO_THROW(pairs = engine::camera_pairs(cnn, ps, dirs, engine::evaluation_sampling(), 0, &used));
  EXPECT_EQ(used, 1);
  EXPECT_GT(pairs.pairs.size(), 0u);
  EXPECT_EQ(pairs.positions.size(), static_cast<size_t>(ps.images.front().size()));
}

// engine/view_data: one row per navigable neighbour of every panorama whose region type is a
// class, labelled with that neighbour's type, flagged when it lies in another region — counted
// here independently from the building's graph.
TEST(ViewData, EveryLabelledNeighbourIsARowWithItsOwnType) {
  const std::vector<fs::path> dirs = generated("view_data", 1, 2);
  ASSERT_EQ(dirs.size(), 1u);
  const models::RoomClassifier cnn = tiny_classifier();
  const engine::PanoramaSetConfig pc = tiny_set_config();
  const engine::PanoramaSet ps = engine::render_panorama_set(dirs, pc);
  const std::string classes = cnn.classes();
  const engine::ViewSamples v = engine::view_samples(cnn, ps, dirs, classes);
  const sim::Building b = sim::load_building(dirs.front(), false);
  std::vector<int> labels;
  std::vector<uint8_t> other;
  for (const std::string& id : ps.viewpoint) {
    const int i = *b.nav.find(id);
    for (int j : b.nav.neighbours(i)) {
      const sim::Viewpoint& to = b.nav.viewpoints[static_cast<size_t>(j)];
      if (to.region_index < 0 || classes.find(to.region_code) == std::string::npos) continue;
      labels.push_back(static_cast<int>(classes.find(to.region_code)));
      other.push_back(to.region_index != b.nav.viewpoints[static_cast<size_t>(i)].region_index);
    }
  }
  ASSERT_GT(labels.size(), 20u);
  EXPECT_EQ(v.set.labels, labels);
  EXPECT_EQ(v.other_room, other);
  EXPECT_EQ(v.set.rows.dim(0), static_cast<int>(labels.size()));
  EXPECT_EQ(v.set.rows.dim(1), engine::view_row_dim(cnn.feature_dim()));
  EXPECT_EQ(v.buildings, 1);
  EXPECT_GT(std::count(other.begin(), other.end(), 1), 0);  // some views lead into another room
  // the first panorama's rows, by hand: its feature map pooled at each labelled neighbour's heading
  models::Tensor one({1, 3, 16, 32});
  ps.images.front().write(0, one, 0);
  const engine::FeatureMap map = engine::feature_map_of(cnn.forward(one).map, 0);
  const int first = *b.nav.find(ps.viewpoint.front());
  const sim::Viewpoint& here = b.nav.viewpoints[static_cast<size_t>(first)];
  size_t row = 0;
  for (int j : b.nav.neighbours(first)) {
    const sim::Viewpoint& to = b.nav.viewpoints[static_cast<size_t>(j)];
    if (to.region_index < 0 || classes.find(to.region_code) == std::string::npos) continue;
    const Eigen::Vector3d d = to.position - here.position;
    const std::vector<float> expect =
        engine::view_row(map, sim::heading_between(here.position, to.position), std::atan2(d.z(), std::hypot(d.x(), d.y())), d.norm());
    for (size_t k = 0; k < expect.size(); ++k) EXPECT_NEAR(v.set.rows.mat()(static_cast<int>(row), static_cast<int>(k)), expect[k], 1e-5);
    ++row;
  }
  EXPECT_GT(row, 0u);
}

// Fine rows are the coarse row followed by the fine map's pools, and cone targets are the
// oracles' view cone over the classes (engine::view_cone), counted here from the graph.
TEST(ViewData, FineRowsAndConeTargets) {
  const std::vector<fs::path> dirs = generated("view_data_fine", 1, 2);
  ASSERT_EQ(dirs.size(), 1u);
  const models::RoomClassifier cnn = tiny_classifier();
  ASSERT_GT(cnn.config().fine_dim(), 0);
  const engine::PanoramaSet ps = engine::render_panorama_set(dirs, tiny_set_config());
  const std::string classes = cnn.classes();
  const engine::ViewSamples coarse = engine::view_samples(cnn, ps, dirs, classes);
  engine::ViewSampleOptions o;
  o.fine = true;
  o.cone = true;
  const engine::ViewSamples v = engine::view_samples(cnn, ps, dirs, classes, o);
  ASSERT_EQ(v.set.labels, coarse.set.labels);
  const int F = cnn.feature_dim(), Ff = cnn.config().fine_dim(), dim = engine::view_row_dim(F), n = v.set.size();
  ASSERT_EQ(v.set.rows.dim(1), engine::view_row_dim(F, Ff));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k) ASSERT_EQ(v.set.rows.mat()(i, k), coarse.set.rows.mat()(i, k)) << i << " " << k;
  // the fine block of the first panorama's first row, by hand
  models::Tensor one({1, 3, 16, 32});
  ps.images.front().write(0, one, 0);
  const models::RoomClassifierOutput fw = cnn.forward(one);
  const engine::FeatureMap map = engine::feature_map_of(fw.map, 0), fine = engine::feature_map_of(fw.fine_map, 0);
  EXPECT_EQ(fine.cols, 2 * map.cols);
  const sim::Building b = sim::load_building(dirs.front(), false);
  const int first = *b.nav.find(ps.viewpoint.front());
  const sim::Viewpoint& here = b.nav.viewpoints[static_cast<size_t>(first)];
  int j0 = -1;
  for (int j : b.nav.neighbours(first))
    if (j0 < 0 && b.nav.viewpoints[static_cast<size_t>(j)].region_index >= 0 &&
        classes.find(b.nav.viewpoints[static_cast<size_t>(j)].region_code) != std::string::npos)
      j0 = j;
  ASSERT_GE(j0, 0);
  const Eigen::Vector3d d = b.nav.viewpoints[static_cast<size_t>(j0)].position - here.position;
  std::vector<float> expect(static_cast<size_t>(engine::view_row_dim(F, Ff)));
  engine::view_row(map, fine, sim::heading_between(here.position, b.nav.viewpoints[static_cast<size_t>(j0)].position),
                   std::atan2(d.z(), std::hypot(d.x(), d.y())), d.norm(), expect.data());
  for (size_t k = 0; k < expect.size(); ++k) EXPECT_NEAR(v.set.rows.mat()(0, static_cast<int>(k)), expect[k], 1e-5) << k;
  // targets: rows sum to 1, the candidate's own type always carries weight, and the first row's
  // target is the cone's weights over the classes
  ASSERT_EQ(v.set.targets.dim(0), n);
  ASSERT_EQ(v.set.targets.dim(1), static_cast<int>(classes.size()));
  int mixed = 0;
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int k = 0; k < v.set.targets.dim(1); ++k) sum += v.set.targets.mat()(i, k);
    EXPECT_NEAR(sum, 1.0, 1e-5) << i;
    EXPECT_GT(v.set.targets.mat()(i, v.set.labels[static_cast<size_t>(i)]), 0.0f) << i;
    mixed += v.set.targets.mat()(i, v.set.labels[static_cast<size_t>(i)]) < 0.999f;
  }
  EXPECT_GT(mixed, 0) << "some views show more than the candidate's own type";
  std::vector<double> want(classes.size(), 0.0);
  double total = 0.0;
  for (const auto& [u, w] : engine::view_cone(b.nav, first, j0)) {
    const size_t k = classes.find(b.nav.viewpoints[static_cast<size_t>(u)].region_code);
    if (k == std::string::npos) continue;
    want[k] += w;
    total += w;
  }
  for (size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(v.set.targets.mat()(0, static_cast<int>(k)), want[k] / total, 1e-5) << k;
}

// engine/room_classifier_data: a cached panorama set is trusted only when its CRC-32 matches. A
// byte flipped in the middle of the image sums (same size, same key) used to be read as data.
TEST(PanoramaSetCache, AFlippedByteIsRenderedAgainNotRead) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "panorama_set_cache";
  const std::vector<fs::path> dirs = generated("panorama_set_cache", 1, 0);
  ASSERT_EQ(dirs.size(), 1u);
  const engine::PanoramaSetConfig pc = tiny_set_config();
  const engine::PanoramaSet fresh = engine::cached_panorama_set(dir / "cache", dirs, pc);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "cache")) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  const auto size = fs::file_size(files[0]);
  ASSERT_GT(size, 1000u);
  testing::internal::CaptureStderr();
  EXPECT_EQ(engine::cached_panorama_set(dir / "cache", dirs, pc).images[0].sums, fresh.images[0].sums);  // read back ...
  const std::string hit = testing::internal::GetCapturedStderr();
  EXPECT_EQ(hit.find("unreadable"), std::string::npos) << hit;  // ... from the file, its CRC matching
  {  // flip one byte of the image sums, three quarters into the file
    std::fstream f(files[0], std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(size * 3 / 4));
    char c = 0;
    f.read(&c, 1);
    f.seekp(static_cast<std::streamoff>(size * 3 / 4));
    c = static_cast<char>(c ^ 0x5a);
    f.write(&c, 1);
  }
  testing::internal::CaptureStderr();
  const engine::PanoramaSet again = engine::cached_panorama_set(dir / "cache", dirs, pc);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("unreadable; rendering again"), std::string::npos) << err;
  EXPECT_EQ(again.images[0].sums, fresh.images[0].sums);  // rendered again, not the flipped byte
  EXPECT_EQ(again.images[0].labels, fresh.images[0].labels);
}
