// The timeline's marks and the mapping check against hand-built records: parting from the
// teacher, a wrong merge and a split at the steps that made them, a choice a mask forced, and the
// two curves.
#include <gtest/gtest.h>

#include "engine/mapping_check.h"
#include "engine/step_marks.h"
#include "sim/region_codes.h"

using namespace toponav::engine;

namespace {

ClassDistribution one_hot_of(char c) {
  ClassDistribution d(toponav::sim::kNumRegionCodes, 0.0);
  d[static_cast<size_t>(*toponav::sim::region_code_index(c))] = 1.0;
  return d;
}

CandidateRecord candidate(const std::string& vp, double logit, bool masked) {
  CandidateRecord c;
  c.viewpoint = vp;
  c.logit = logit;
  c.masked = masked;
  return c;
}

/// Three steps at v0 (region 0), v1 (region 0), v2 (region 1). The agent's graph: v0 and v1 in
/// room 0 (right), then v2 joined into room 0 too (a wrong merge at step 2).
std::vector<StepRecord> steps(bool merge_v2) {
  std::vector<StepRecord> out;
  SceneGraph g;
  const int regions[] = {0, 0, 1};
  for (int k = 0; k < 3; ++k) {
    StepRecord r;
    r.step = k;
    r.viewpoint = "v" + std::to_string(k);
    r.new_camera = true;
    r.truth.region = regions[k];
    const int room = k == 0 ? -1 : (k == 2 && !merge_v2 ? -1 : 0);
    r.camera = g.add_camera(k, r.viewpoint, Eigen::Vector3d::Zero(), one_hot_of(k == 2 ? 'b' : 'k'), room, k);
    if (k > 0) g.connect(k - 1, k);
    r.room = g.cameras[static_cast<size_t>(r.camera)].room;
    r.graph = g;
    r.candidates = {candidate("v" + std::to_string(k + 1), 1.0, false), candidate("vX", 3.0, k == 1)};
    r.chosen = 0;
    r.teacher = k == 0 ? "v1" : "vX";  // step 0 follows the teacher, the others part from it
    r.stop_prob = 0.1 * k;
    out.push_back(r);
  }
  return out;
}

}  // namespace

TEST(StepMarks, MarksPartingMaskForcedChoicesAndTheWrongMergeAtTheStepThatMadeIt) {
  const auto s = steps(/*merge_v2=*/true);
  const auto m = step_marks(s, 'k');
  ASSERT_EQ(m.size(), 3u);
  EXPECT_FALSE(m[0].parted);
  EXPECT_TRUE(m[1].parted);
  EXPECT_TRUE(m[2].parted);
  EXPECT_FALSE(m[0].mask_forced);
  EXPECT_TRUE(m[1].mask_forced) << "vX (masked) had the higher logit";
  EXPECT_FALSE(m[2].mask_forced) << "vX unmasked and higher: the navigator chose against it, no mask involved";
  EXPECT_FALSE(m[1].wrong_merge) << "v1 joined the room of its own true region";
  EXPECT_TRUE(m[2].wrong_merge);
  EXPECT_FALSE(m[2].split);
  EXPECT_DOUBLE_EQ(m[2].p_stop, 0.2);
  EXPECT_GT(m[0].p_goal_room, 0.99) << "room 0 is a kitchen, the goal type";
  const MappingCheck c = check_mapping(s, 2);
  EXPECT_EQ(c.camera_region, (std::vector<int>{0, 0, 1}));
  EXPECT_TRUE(c.room_merged[0]);
  EXPECT_TRUE(c.camera_misjoined[2]);
  EXPECT_EQ(c.merges(), 1);
}

TEST(StepMarks, ASecondRoomForTheSameTrueRoomIsASplit) {
  // v1 opens a room of its own although v0 (same region) has one
  auto s = steps(false);
  SceneGraph g;
  for (int k = 0; k < 2; ++k) {
    g.add_camera(k, "v" + std::to_string(k), Eigen::Vector3d::Zero(), one_hot_of('k'), -1, k);
    s[static_cast<size_t>(k)].graph = g;
    s[static_cast<size_t>(k)].camera = k;
    s[static_cast<size_t>(k)].room = k;
  }
  s.resize(2);
  const auto m = step_marks(s, 'k');
  EXPECT_FALSE(m[0].split);
  EXPECT_TRUE(m[1].split);
  const MappingCheck c = check_mapping(s, 1);
  EXPECT_EQ(c.splits(), 2) << "both room nodes hold the same true room";
  EXPECT_EQ(c.merges(), 0);
}

TEST(StepMarks, NoVerdictWhereTheTraceKnowsNoRegion) {
  // viewpoints in no region (truth.region -1): neither a merge nor a split is claimed
  auto s = steps(/*merge_v2=*/true);
  for (auto& r : s) r.truth.region = -1;
  for (const auto& m : step_marks(s, 'k')) {
    EXPECT_FALSE(m.wrong_merge);
    EXPECT_FALSE(m.split);
  }
  EXPECT_EQ(check_mapping(s, 2).merges(), 0);
}
