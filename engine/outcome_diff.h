#pragma once
/// @file
/// @brief Two runs' outcomes compared episode by episode (`toponav diff`, the debugger's
/// side-by-side browser): which episodes flip between success and failure, which keep their
/// outcome but change failure tags, which are in one run only.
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

}  // namespace toponav::engine
