// engine::diff_outcomes, the comparison behind `toponav diff` and the debugger's two-run browser.
#include <gtest/gtest.h>

#include "engine/outcome_diff.h"

using namespace toponav;

namespace {

engine::Outcome outcome(const std::string& id, bool success, std::vector<std::string> tags = {}) {
  engine::Outcome o;
  o.instr_id = id;
  o.success = success;
  o.tags = std::move(tags);
  return o;
}

}  // namespace

TEST(OutcomeDiff, FlipsTagChangesAndEpisodesOfOneRunOnly) {
  const std::vector<engine::Outcome> a = {outcome("e0_0", true), outcome("e1_0", false, {"loop", "timeout"}),
                                          outcome("e2_0", false, {"timeout"}), outcome("e3_0", false)};
  const std::vector<engine::Outcome> b = {outcome("e4_0", true), outcome("e2_0", false, {"wrong_room_stop"}),
                                          outcome("e1_0", false, {"timeout", "loop"}), outcome("e0_0", false)};
  const auto d = engine::diff_outcomes(a, b);
  ASSERT_EQ(d.size(), 5u);
  // A's order, then B's extras
  EXPECT_EQ(d[0].instr_id, "e0_0");
  EXPECT_EQ(d[0].change, engine::OutcomeChange::kFlip);
  EXPECT_EQ(d[0].a, &a[0]);
  EXPECT_EQ(d[0].b, &b[3]);
  EXPECT_EQ(d[1].change, engine::OutcomeChange::kSame);  // tags compared as sets
  EXPECT_EQ(d[2].change, engine::OutcomeChange::kTags);
  EXPECT_EQ(d[3].change, engine::OutcomeChange::kOnlyA);
  EXPECT_EQ(d[3].b, nullptr);
  EXPECT_EQ(d[4].instr_id, "e4_0");
  EXPECT_EQ(d[4].change, engine::OutcomeChange::kOnlyB);
  EXPECT_EQ(d[4].a, nullptr);
}

TEST(OutcomeDiff, PairedSrDifferenceOfTheEntriesBothRunsHold) {
  // four one-instruction episodes; B wins two A lost, and one entry is B's only (left out)
  const std::vector<engine::Outcome> a = {outcome("0_0", true), outcome("1_0", false), outcome("2_0", false),
                                          outcome("3_0", false)};
  const std::vector<engine::Outcome> b = {outcome("0_0", true), outcome("1_0", true), outcome("2_0", true),
                                          outcome("3_0", false), outcome("9_0", true)};
  const auto p = engine::paired_sr_difference(engine::diff_outcomes(a, b));
  EXPECT_EQ(p.entries, 4);
  EXPECT_EQ(p.episodes, 4);
  EXPECT_DOUBLE_EQ(p.sr_a, 25.0);
  EXPECT_DOUBLE_EQ(p.sr_b, 75.0);
  EXPECT_DOUBLE_EQ(p.delta, 50.0);
  // every draw's gain lies between none and all four entries won
  EXPECT_GE(p.lo, 0.0);
  EXPECT_LE(p.hi, 100.0);
  EXPECT_LT(p.lo, p.delta);
  EXPECT_GT(p.hi, p.delta);
  const auto again = engine::paired_sr_difference(engine::diff_outcomes(a, b));
  EXPECT_EQ(again.lo, p.lo);  // a fixed seed: the same interval every run
  EXPECT_EQ(again.hi, p.hi);
}

TEST(OutcomeDiff, PairedSrDifferenceResamplesAnEpisodesInstructionsTogether) {
  // one episode of ten instructions all won by B, nine one-instruction episodes alike in both:
  // resampling entries would call the gain certain; a third of the episode draws (0.9^10)
  // miss the one episode that moved, so the interval reaches down to no gain at all
  std::vector<engine::Outcome> a, b;
  for (int k = 0; k < 10; ++k) a.push_back(outcome("0_" + std::to_string(k), false)), b.push_back(outcome("0_" + std::to_string(k), true));
  for (int e = 1; e <= 9; ++e) a.push_back(outcome(std::to_string(e) + "_0", e % 2 == 0)), b.push_back(a.back());
  const auto p = engine::paired_sr_difference(engine::diff_outcomes(a, b));
  EXPECT_EQ(p.entries, 19);
  EXPECT_EQ(p.episodes, 10);
  EXPECT_NEAR(p.delta, 100.0 * 10 / 19, 1e-9);
  EXPECT_EQ(p.lo, 0.0);
  EXPECT_GT(p.hi, p.delta);
}

TEST(OutcomeDiff, PairedSrDifferenceOfIdenticalRunsIsZeroForSure) {
  const std::vector<engine::Outcome> a = {outcome("0_0", true), outcome("0_1", false), outcome("1_0", true)};
  const auto p = engine::paired_sr_difference(engine::diff_outcomes(a, a));
  EXPECT_EQ(p.delta, 0.0);
  EXPECT_EQ(p.lo, 0.0);
  EXPECT_EQ(p.hi, 0.0);
  EXPECT_EQ(engine::paired_sr_difference(engine::diff_outcomes(a, {})).entries, 0);
}
