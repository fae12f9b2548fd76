// toponav diff RESULTS_A RESULTS_B: the episodes whose outcome flips between two runs, and those
// whose failure tags change while the outcome stays.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/commands.h"
#include "engine/results_io.h"

namespace toponav::app {
namespace {

std::string describe(const engine::Outcome& o) {
  std::string s = o.success ? "success [" : "fail [";
  for (size_t i = 0; i < o.tags.size(); ++i) s += (i ? " " : "") + o.tags[i];
  return s + "]";
}

std::vector<std::string> sorted_tags(const engine::Outcome& o) {
  std::vector<std::string> t = o.tags;
  std::sort(t.begin(), t.end());
  return t;
}

}  // namespace

int cmd_diff(const DiffArgs& args) {
  namespace fs = std::filesystem;
  const std::vector<engine::Outcome> a = engine::load_outcomes(fs::path(args.a) / "outcomes.json");
  const std::vector<engine::Outcome> b = engine::load_outcomes(fs::path(args.b) / "outcomes.json");
  std::map<std::string, const engine::Outcome*> in_b;
  for (const engine::Outcome& o : b) in_b[o.instr_id] = &o;

  // Lines in A's order (the results order), then B's extra episodes in B's order.
  int both = 0, to_success = 0, to_failure = 0, tag_changes = 0, only_a = 0, only_b = 0;
  std::map<std::string, bool> in_a;
  for (const engine::Outcome& oa : a) {
    in_a[oa.instr_id] = true;
    const auto it = in_b.find(oa.instr_id);
    if (it == in_b.end()) {
      std::printf("only-a  %s  %s\n", oa.instr_id.c_str(), describe(oa).c_str());
      ++only_a;
      continue;
    }
    const engine::Outcome& ob = *it->second;
    ++both;
    const char* mark = nullptr;
    if (oa.success != ob.success) {
      mark = "flip";
      ++(ob.success ? to_success : to_failure);
    } else if (sorted_tags(oa) != sorted_tags(ob)) {
      mark = "tags";
      ++tag_changes;
    }
    if (mark)
      std::printf("%-6s  %s  A: %s  B: %s\n", mark, oa.instr_id.c_str(), describe(oa).c_str(), describe(ob).c_str());
  }
  for (const engine::Outcome& ob : b)
    if (!in_a.count(ob.instr_id)) {
      std::printf("only-b  %s  %s\n", ob.instr_id.c_str(), describe(ob).c_str());
      ++only_b;
    }

  std::printf("%d outcome flips (%d to success, %d to failure), %d tag changes; %d episodes in both",
              to_success + to_failure, to_success, to_failure, tag_changes, both);
  if (only_a || only_b) std::printf(", %d only in A, %d only in B", only_a, only_b);
  std::printf("\n");
  return 0;
}

}  // namespace toponav::app
