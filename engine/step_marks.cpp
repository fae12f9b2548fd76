#include "engine/step_marks.h"

#include "engine/mapping_check.h"
#include "sim/region_codes.h"

namespace toponav::engine {

std::vector<StepMarks> step_marks(const std::vector<StepRecord>& steps, char goal) {
  std::vector<StepMarks> out(steps.size());
  const std::optional<int> goal_index = sim::region_code_index(goal);
  for (size_t k = 0; k < steps.size(); ++k) {
    const StepRecord& r = steps[k];
    StepMarks& m = out[k];
    m.parted = r.chosen_viewpoint() != r.teacher;
    m.wrong_merge = wrong_merge_at(steps, k);
    m.split = split_at(steps, k);
    const double chosen_logit = r.chosen < 0 ? r.stop_logit : r.candidates[static_cast<size_t>(r.chosen)].logit;
    for (const CandidateRecord& c : r.candidates) m.mask_forced = m.mask_forced || (c.masked && c.logit > chosen_logit);
    m.mask_forced = m.mask_forced || (r.stop_masked && r.stop_logit > chosen_logit);
    m.p_stop = r.stop_prob;
    if (goal_index && r.room >= 0 && static_cast<size_t>(r.room) < r.graph.rooms.size()) {
      const ClassDistribution& p = r.graph.rooms[static_cast<size_t>(r.room)].probs;
      if (static_cast<size_t>(*goal_index) < p.size()) m.p_goal_room = p[static_cast<size_t>(*goal_index)];
    }
  }
  return out;
}

}  // namespace toponav::engine
