#include "engine/outcome_diff.h"

#include <algorithm>
#include <map>
#include <cmath>
#include <set>

#include "sim/rng.h"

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

PairedSrDifference paired_sr_difference(const std::vector<OutcomeDiffEntry>& diff, int resamples, uint64_t seed) {
  // per episode: entries, and B's successes minus A's
  std::map<std::string, std::pair<int, int>> by_episode;
  PairedSrDifference d;
  int success_a = 0, success_b = 0;
  for (const OutcomeDiffEntry& e : diff) {
    if (!e.a || !e.b) continue;
    const size_t cut = e.instr_id.rfind('_');
    auto& [n, gain] = by_episode[cut == std::string::npos ? e.instr_id : e.instr_id.substr(0, cut)];
    ++n;
    gain += static_cast<int>(e.b->success) - static_cast<int>(e.a->success);
    success_a += e.a->success;
    success_b += e.b->success;
    ++d.entries;
  }
  if (d.entries == 0) return d;
  d.episodes = static_cast<int>(by_episode.size());
  d.sr_a = 100.0 * success_a / d.entries;
  d.sr_b = 100.0 * success_b / d.entries;
  d.delta = 100.0 * (success_b - success_a) / d.entries;
  std::vector<std::pair<int, int>> clusters;
  for (const auto& [id, c] : by_episode) clusters.push_back(c);
  sim::Rng rng(seed);
  std::vector<double> draws;
  for (int r = 0; r < std::max(1, resamples); ++r) {
    long n = 0, gain = 0;
    for (size_t i = 0; i < clusters.size(); ++i) {
      const auto& c = clusters[static_cast<size_t>(rng.range(0, static_cast<int>(clusters.size()) - 1))];
      n += c.first;
      gain += c.second;
    }
    draws.push_back(100.0 * static_cast<double>(gain) / static_cast<double>(n));
  }
  std::sort(draws.begin(), draws.end());
  auto quantile = [&](double q) { return draws[static_cast<size_t>(std::lround(q * static_cast<double>(draws.size() - 1)))]; };
  d.lo = quantile(0.025);
  d.hi = quantile(0.975);
  return d;
}

}  // namespace toponav::engine
