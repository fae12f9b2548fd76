#include "engine/hindsight.h"

namespace toponav::engine {

std::optional<RoomEntryCheck> room_entry_check(const std::vector<StepRecord>& steps, size_t k) {
  if (k == 0 || k >= steps.size()) return std::nullopt;
  const StepRecord& before = steps[k - 1];
  const StepRecord& now = steps[k];
  if (now.truth.region < 0 || now.truth.region == before.truth.region || before.prediction.empty()) return std::nullopt;
  return RoomEntryCheck{now.step, now.truth.region, argmax_code(before.prediction.nodes.front().probs), now.truth.type};
}

std::vector<RoomEntryCheck> room_entry_checks(const std::vector<StepRecord>& steps) {
  std::vector<RoomEntryCheck> out;
  for (size_t k = 1; k < steps.size(); ++k)
    if (auto c = room_entry_check(steps, k)) out.push_back(*c);
  return out;
}

std::optional<double> next_room_accuracy(const std::vector<StepRecord>& steps) {
  const auto checks = room_entry_checks(steps);
  if (checks.empty()) return std::nullopt;
  int right = 0;
  for (const auto& c : checks) right += c.right();
  return 100.0 * right / static_cast<double>(checks.size());
}

}  // namespace toponav::engine
