// toponav diff RESULTS_A RESULTS_B: the episodes whose outcome flips between two runs, and those
// whose failure tags change while the outcome stays; then the two runs' SR on the entries both
// hold, and how sure their difference is.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/commands.h"
#include "engine/outcome_diff.h"
#include "engine/eval_run.h"
#include "engine/results_io.h"

namespace toponav::app {
namespace fs = std::filesystem;
namespace {

std::string describe(const engine::Outcome& o) {
  std::string s = o.success ? "success [" : "fail [";
  for (size_t i = 0; i < o.tags.size(); ++i) s += (i ? " " : "") + o.tags[i];
  return s + "]";
}

}  // namespace

int cmd_diff(const DiffArgs& args) {
  engine::refuse_same_run(args.a, args.b);
  if (!args.other_episodes) {
    engine::check_comparable_runs(args.a, args.b, "diff --other-episodes pairs them all the same");
  } else if (fs::exists(fs::path(args.a) / "run.json") && fs::exists(fs::path(args.b) / "run.json") &&
             engine::load_eval_run(fs::path(args.a) / "run.json").episodes_digest !=
                 engine::load_eval_run(fs::path(args.b) / "run.json").episodes_digest) {
    // said once, so a reader of the output knows what was paired
    std::fprintf(stderr, "diff: %s and %s are runs of different episodes files; entries are paired by instr_id (--other-episodes)\n",
                 args.a.c_str(), args.b.c_str());
  }
  const std::vector<engine::Outcome> a = engine::load_outcomes(fs::path(args.a) / "outcomes.json");
  const std::vector<engine::Outcome> b = engine::load_outcomes(fs::path(args.b) / "outcomes.json");
  // Lines in A's order (the results order), then B's extra episodes in B's order.
  int both = 0, to_success = 0, to_failure = 0, tag_changes = 0, only_a = 0, only_b = 0;
  const std::vector<engine::OutcomeDiffEntry> diff = engine::diff_outcomes(a, b);
  for (const engine::OutcomeDiffEntry& e : diff) {
    switch (e.change) {
      case engine::OutcomeChange::kOnlyA:
        std::printf("only-a  %s  %s\n", e.instr_id.c_str(), describe(*e.a).c_str());
        ++only_a;
        break;
      case engine::OutcomeChange::kOnlyB:
        std::printf("only-b  %s  %s\n", e.instr_id.c_str(), describe(*e.b).c_str());
        ++only_b;
        break;
      case engine::OutcomeChange::kSame:
        ++both;
        break;
      case engine::OutcomeChange::kFlip:
      case engine::OutcomeChange::kTags:
        ++both;
        if (e.change == engine::OutcomeChange::kFlip)
          ++(e.b->success ? to_success : to_failure);
        else
          ++tag_changes;
        std::printf("%-6s  %s  A: %s  B: %s\n", e.change == engine::OutcomeChange::kFlip ? "flip" : "tags",
                    e.instr_id.c_str(), describe(*e.a).c_str(), describe(*e.b).c_str());
        break;
    }
  }

  std::printf("%d outcome flips (%d to success, %d to failure), %d tag changes; %d episodes in both",
              to_success + to_failure, to_success, to_failure, tag_changes, both);
  if (only_a || only_b) std::printf(", %d only in A, %d only in B", only_a, only_b);
  std::printf("\n");
  const engine::PairedSrDifference p = engine::paired_sr_difference(diff);
  if (p.entries > 0)
    std::printf("SR on them: A %.1f, B %.1f, B - A %+.1f (95%% interval %+.1f .. %+.1f: paired bootstrap over "
                "their %d episodes, 2000 resamples)\n",
                p.sr_a, p.sr_b, p.delta, p.lo, p.hi, p.episodes);
  return 0;
}

}  // namespace toponav::app
