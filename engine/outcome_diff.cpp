#include "engine/outcome_diff.h"

#include <algorithm>
#include <map>
#include <set>

namespace toponav::engine {
namespace {

std::vector<std::string> sorted_tags(const Outcome& o) {
  std::vector<std::string> t = o.tags;
  std::sort(t.begin(), t.end());
  return t;
}

}  // namespace

std::vector<OutcomeDiffEntry> diff_outcomes(const std::vector<Outcome>& a, const std::vector<Outcome>& b) {
  std::map<std::string, const Outcome*> in_b;
  for (const Outcome& o : b) in_b[o.instr_id] = &o;
  std::set<std::string> in_a;
  std::vector<OutcomeDiffEntry> out;
  for (const Outcome& oa : a) {
    in_a.insert(oa.instr_id);
    OutcomeDiffEntry e{oa.instr_id, OutcomeChange::kOnlyA, &oa, nullptr};
    if (const auto it = in_b.find(oa.instr_id); it != in_b.end()) {
      e.b = it->second;
      e.change = oa.success != e.b->success              ? OutcomeChange::kFlip
                 : sorted_tags(oa) != sorted_tags(*e.b) ? OutcomeChange::kTags
                                                         : OutcomeChange::kSame;
    }
    out.push_back(e);
  }
  for (const Outcome& ob : b)
    if (!in_a.count(ob.instr_id)) out.push_back({ob.instr_id, OutcomeChange::kOnlyB, nullptr, &ob});
  return out;
}

}  // namespace toponav::engine
