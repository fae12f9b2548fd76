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
