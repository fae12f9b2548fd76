// app::Progress: the report line's counts, percentage, elapsed time and time left.
#include <gtest/gtest.h>

#include "app/progress.h"

using toponav::app::Progress;

TEST(Progress, LineHasCountsPercentElapsedAndTimeLeft) {
  EXPECT_EQ(Progress::line("entries", 120, 480, 12.0), "120/480 entries (25 %), 12 s, about 36 s left");
  EXPECT_EQ(Progress::line("entries", 0, 480, 0.4), "0/480 entries (0 %), 0 s");
  EXPECT_EQ(Progress::line("entries", 480, 480, 61.0), "480/480 entries (100 %), 1 min 01 s");
}

TEST(Progress, DurationsReadNaturally) {
  EXPECT_EQ(Progress::duration(59.4), "59 s");
  EXPECT_EQ(Progress::duration(185), "3 min 05 s");
  EXPECT_EQ(Progress::duration(3720), "1 h 02 min");
  EXPECT_EQ(Progress::duration(-3), "0 s");
}
