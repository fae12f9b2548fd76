#pragma once
/// @file
/// @brief Two runs' outcomes compared episode by episode (`toponav diff`, the debugger's
/// side-by-side browser): which episodes flip between success and failure, which keep their
/// outcome but change failure tags, which are in one run only.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/metrics.h"

namespace toponav::engine {

/// @brief How one episode differs between run A and run B.
enum class OutcomeChange { kSame, kFlip, kTags, kOnlyA, kOnlyB };

struct OutcomeDiffEntry {
  std::string instr_id;
  OutcomeChange change = OutcomeChange::kSame;
  const Outcome* a = nullptr;  //!< into the `a` given to diff_outcomes; null for kOnlyB
  const Outcome* b = nullptr;  //!< into `b`; null for kOnlyA
};

/// @brief Every episode of A in A's order, then B's extra episodes in B's order. The entries
/// point into `a` and `b`, which must outlive them. A flip is a change of `success`; a tag
/// change compares the tags as sets.
std::vector<OutcomeDiffEntry> diff_outcomes(const std::vector<Outcome>& a, const std::vector<Outcome>& b);

/// @brief SR of two runs on the entries both hold, B − A, and how sure that difference is.
struct PairedSrDifference {
  int entries = 0;                //!< entries in both runs
  int episodes = 0;               //!< their episodes (instr_id without its "_k" instruction suffix)
  double sr_a = 0, sr_b = 0;      //!< %, over those entries
  double delta = 0;               //!< sr_b − sr_a, SR points
  double lo = 0, hi = 0;          //!< 95 % interval of delta (2.5th and 97.5th percentile)
};

/// @brief The paired difference of `diff`'s entries and its percentile bootstrap interval:
/// `resamples` draws of the episodes with replacement (an episode's instructions share a path
/// and a goal, so they are resampled together), from a fixed seed: the same interval every run.
/// All zeros when no entry is in both.
PairedSrDifference paired_sr_difference(const std::vector<OutcomeDiffEntry>& diff, int resamples = 2000,
                                        uint64_t seed = 0);

}  // namespace toponav::engine
