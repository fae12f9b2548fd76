// app/same_room_eval: pairs are drawn from the folder of each building of the panorama set, even
// when the set holds fewer buildings than the folders given (render_panorama_set skips
// graph-only ones, so its k-th building need not be the k-th folder).
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/same_room_eval.h"
#include "sim/building_io.h"
#include "tests/app/cli_run.h"

namespace fs = std::filesystem;
using namespace toponav;

TEST(SameRoomEval, PairsComeFromEachSetBuildingsOwnFolder) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "same_room_eval";
  fs::remove_all(dir);
  ASSERT_EQ(test::run_toponav("same_room_eval", "gen --split train --count 2 --seed 0 --quiet --out " + (dir / "b").string()).code, 0);
  const std::vector<fs::path> dirs = sim::list_building_folders(dir / "b");
  ASSERT_EQ(dirs.size(), 2u);
  models::RoomClassifierConfig rc;
  rc.width = 32;
  rc.height = 16;
  rc.channels = {4, 8};
  const models::RoomClassifier cnn(rc, 0);
  engine::PanoramaSetConfig pc;
  pc.sizes = {{32, 16}};
  pc.render_width = 64;
  pc.render_height = 32;
  const engine::PanoramaSet ps = engine::render_panorama_set({dirs[1]}, pc);  // the second building only
  ASSERT_EQ(ps.building_ids.size(), 1u);
  int used = 0;
  models::PairSet pairs;
  ASSERT_NO_THROW(pairs = engine::camera_pairs(cnn, ps, dirs, engine::evaluation_sampling(), 0, &used));
  EXPECT_EQ(used, 1);
  EXPECT_GT(pairs.pairs.size(), 0u);
  EXPECT_EQ(pairs.positions.size(), static_cast<size_t>(ps.images.front().size()));
}
