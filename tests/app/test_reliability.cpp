// docs/reliability.md, row by row: each malformed or hostile input is given to the command a user
// would run, which must exit non-zero without crashing, print one line naming the file (or flag)
// and the problem, and leave nothing written or half-written. The rows are in
// tests/app/reliability/rows_*.cpp by concern; the test runs them in the page's order, writes the
// table it checked and compares it with the one in docs/reliability.md, so the page cannot drift:
//   TOPONAV_UPDATE_DOCS=1 ./build/tests/toponav_tests --gtest_filter='Reliability.*'
// rewrites that table from the messages actually printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/app/cli_run.h"
#include "tests/app/reliability/fixture.h"

using namespace toponav::test::reliability;

namespace {

/// The page's sections, in its order: a title and the rows under it.
struct Section {
  std::string title;
  std::vector<Row> rows;
};
std::vector<Section> sections() {
  return {{"Buildings and imports", building_rows()},
          {"Episodes, results, traces and weights", run_rows()},
          {"Flags and outputs", flag_rows()}};
}

/// What the doc shows of a message: the row's folder as DIR, the fixture's as FIXTURE.
std::string shown(std::string m, const fs::path& D) {
  auto replace_all = [&](const std::string& from, const std::string& to) {
    for (size_t p = 0; (p = m.find(from, p)) != std::string::npos; p += to.size()) m.replace(p, from.size(), to);
  };
  replace_all(s(D), "DIR");
  replace_all(s(fixture().root), "FIXTURE");
  replace_all(std::string(TOPONAV_SOURCE_DIR) + "/", "");
  while (!m.empty() && m.back() == '\n') m.pop_back();
  replace_all("|", "\\|");
  return m;
}

/// docs/reliability.md's table between `begin` and `end` must be `table` (the messages the
/// commands printed); TOPONAV_UPDATE_DOCS=1 rewrites it instead.
void check_page_table(const std::string& begin, const std::string& end, const std::string& table) {
  const fs::path page = fs::path(TOPONAV_SOURCE_DIR) / "docs" / "reliability.md";
  std::string doc = read(page);
  const size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos) << page << ": no " << begin;
  ASSERT_NE(b, std::string::npos) << page << ": no " << end;
  if (std::getenv("TOPONAV_UPDATE_DOCS")) {
    doc.replace(a + begin.size(), b - a - begin.size(), table);
    std::ofstream(page, std::ios::binary) << doc;
    return;
  }
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), table)
      << "docs/reliability.md's table after " << begin << " is not what the commands print (TOPONAV_UPDATE_DOCS=1 rewrites it)";
}

}  // namespace

TEST(Reliability, EveryHostileInputOfTheTableIsOneLineNonZeroAndWritesNothing) {
  const Fixture& f = fixture();
  ASSERT_TRUE(fs::exists(f.trace)) << "fixture not built";
  std::vector<std::pair<std::string, Row>> all;  // (section, row) in the page's order, numbered through
  for (Section& section : sections())
    for (Row& row : section.rows) all.emplace_back(section.title, std::move(row));
  EXPECT_GE(all.size(), 30u);
  std::string table;
  for (size_t i = 0; i < all.size(); ++i) {
    const Row& row = all[i].second;
    if (i == 0 || all[i].first != all[i - 1].first)
      table += (i ? "\n### " : "### ") + all[i].first + "\n\n| # | input | the one line it gets |\n|---|---|---|\n";
    const fs::path D = f.root / ("row" + std::to_string(i + 1));
    fs::remove_all(D);
    fs::create_directories(D);
    std::string args;
    try {
      args = row.setup(D);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "row " << i + 1 << " (" << row.input << "): its setup threw " << e.what();
      continue;
    }
    const std::string kept = row.keep.empty() ? "" : read(D / row.keep);
    const auto r = toponav::test::run_toponav("reliability", args, env());
    SCOPED_TRACE("row " + std::to_string(i + 1) + ": " + row.input + "\n  toponav " + args);
    EXPECT_GT(r.code, 0) << r.err;
    EXPECT_LT(r.code, 128) << "crashed: " << r.err;
    // one error line, the last (a long command may have printed progress lines before it)
    const size_t last = r.err.rfind('\n', r.err.size() >= 2 ? r.err.size() - 2 : 0);
    const std::string error_line = last == std::string::npos ? r.err : r.err.substr(last + 1);
    EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r.err;
    EXPECT_EQ(error_line.rfind("toponav: ", 0), 0u) << "the last line is not toponav's error: " << r.err;
    size_t errors = 0;
    for (size_t p = 0; (p = r.err.find("toponav: ", p)) != std::string::npos; ++p) errors += p == 0 || r.err[p - 1] == '\n';
    EXPECT_EQ(errors, 1u) << r.err;
    std::string expect = row.expect;
    if (const size_t p = expect.find("{D}"); p != std::string::npos) expect.replace(p, 3, s(D));
    EXPECT_NE(error_line.find(expect), std::string::npos) << "expected \"" << expect << "\" in: " << error_line;
    if (row.keep.empty()) {
      EXPECT_FALSE(fs::exists(D / "out")) << "written: " << s(D / "out");
    } else {
      EXPECT_EQ(read(D / row.keep), kept) << row.keep << " changed";
    }
    EXPECT_EQ(toponav::test::leftovers(D), 0);
    table += "| " + std::to_string(i + 1) + " | " + row.input + " | `" + shown(error_line, D) + "` |\n";
  }
  // the page shows exactly the messages printed here
  check_page_table("<!-- table: tests/app/test_reliability.cpp -->\n", "<!-- end of table -->", table);
}

// eval-mapping scores every entry of a run, in outcomes.json's order (the table's row checks the
// refusal when a trace is missing; this, that a whole run still scores).
TEST(Reliability, EvalMappingScoresEveryEntryOfARun) {
  const Fixture& f = fixture();
  const fs::path out = f.root / "mapping.json";
  fs::remove(out);
  const auto r = toponav::test::run_toponav("reliability", "eval-mapping --results " + s(f.results) + " --out " + s(out), env());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(read(out));
  const size_t entries = json::parse(read(f.results / "outcomes.json")).size();
  EXPECT_EQ(j["runs"][0]["episodes"].get<size_t>(), entries) << j.dump();
}

// Unreadable inputs and read-only outputs. Root reads and writes whatever the modes say, so as
// root the commands run as `nobody` (setpriv); the test is skipped when that user cannot reach
// the fixture (a checkout under a private home folder). Each input gets one line naming the file
// and the system's reason, and nothing is written. The rows are listed in docs/reliability.md's
// second table, written as the first one is.
TEST(Reliability, UnreadableInputsAndReadOnlyOutputsNameTheFileAndTheReason) {
  const Fixture& f = fixture();
  const std::string as_user = ::geteuid() == 0 ? "setpriv --reuid=nobody --regid=nogroup --clear-groups " : "";
  const fs::path base = f.root / "unprivileged";
  fs::remove_all(base);
  fs::create_directories(base);
  fs::permissions(base, fs::perms::all);
  {
    const auto probe = toponav::test::run_toponav("reliability", "info " + s(f.building), env() + " " + as_user);
    if (probe.code != 0) GTEST_SKIP() << "an unprivileged user cannot run toponav on the fixture here: " << probe.err;
  }
  const auto unreadable = [](const fs::path& p) { fs::permissions(p, fs::perms::none); };
  const auto read_only = [](const fs::path& d) {
    fs::create_directories(d);
    fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec);
  };
  struct Case {
    std::string input, file;  // file: the path the line must name (relative to D)
    std::function<std::string(const fs::path& D)> setup;
  };
  const std::vector<Case> cases = {
      {"an episodes file without read permission", "e.json",
       [&](const fs::path& D) {
         fs::copy_file(f.episodes, D / "e.json");
         unreadable(D / "e.json");
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"a building.json without read permission", "building.json",
       [&](const fs::path& D) {
         const fs::path b = f.copy_building(D);
         unreadable(b / "building.json");
         return eval_cmd(D / "buildings", f.episodes, D);
       }},
      {"a building folder that cannot be listed or entered", "buildings",
       [&](const fs::path& D) {
         const fs::path b = f.copy_building(D);
         unreadable(b);
         return eval_cmd(D / "buildings", f.episodes, D);
       }},
      {"`eval --predictor` a weight file without read permission", "p.tnw",
       [&](const fs::path& D) {
         fs::copy_file(fs::path(TOPONAV_SOURCE_DIR) / "resources/models/predictor.tnw", D / "p.tnw");
         unreadable(D / "p.tnw");
         return eval_cmd(f.buildings, f.episodes, D, "G,P*,M") + " --predictor " + s(D / "p.tnw");
       }},
      {"`diff` of a run whose outcomes.json has no read permission", "outcomes.json",
       [&](const fs::path& D) {
         fs::copy(f.results, D / "res", fs::copy_options::recursive);
         unreadable(D / "res" / "outcomes.json");
         return "diff " + s(f.results) + " " + s(D / "res");
       }},
      {"`render --trace` a trace without read permission", "t.json",
       [&](const fs::path& D) {
         fs::copy_file(f.trace, D / "t.json");
         unreadable(D / "t.json");
         return "render --trace " + s(D / "t.json") + " --out " + s(D / "out");
       }},
      {"`eval --out` inside a read-only folder", "ro",
       [&](const fs::path& D) {
         read_only(D / "ro");
         return "eval --buildings " + s(f.buildings) + " --episodes " + s(f.episodes) + " --agent G*,P*,M --quiet --out " + s(D / "ro" / "out");
       }},
      {"`eval --resume` of a stopped run in a read-only folder", "res",
       [&](const fs::path& D) {
         f.stopped_run(D / "res");
         read_only(D / "res");
         return "eval --buildings " + s(f.buildings) + " --episodes " + s(f.episodes) + " --agent G*,P*,M --quiet --resume --out " + s(D / "res");
       }},
      {"`gen --out` inside a read-only folder", "ro",
       [&](const fs::path& D) {
         read_only(D / "ro");
         return "gen --split test --count 1 --seed 5 --quiet --out " + s(D / "ro" / "g");
       }},
      {"`train predictor --out` inside a read-only folder", "ro",
       [&](const fs::path& D) {
         read_only(D / "ro");
         return "train predictor --buildings " + s(f.buildings) + " --iterations 1 --quiet --out " + s(D / "ro" / "p.tnw");
       }},
  };
  std::string table = "| input | the one line it gets |\n|---|---|\n";
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path D = base / ("case" + std::to_string(i + 1));
    fs::create_directories(D);
    fs::permissions(D, fs::perms::all);  // the unprivileged user writes D/out, if anything
    const std::string args = cases[i].setup(D);
    // every file and folder the row made is the fixture's: readable where not made unreadable
    const auto listing = [&] {
      std::vector<std::string> names;
      for (auto it = fs::recursive_directory_iterator(D, fs::directory_options::skip_permission_denied);
           it != fs::recursive_directory_iterator(); ++it)
        names.push_back(it->path().string());
      std::sort(names.begin(), names.end());
      return names;
    };
    const auto before = listing();
    const auto r = toponav::test::run_toponav("reliability", args, env() + " " + as_user);
    SCOPED_TRACE("case " + std::to_string(i + 1) + ": " + cases[i].input + "\n  toponav " + args);
    EXPECT_GT(r.code, 0) << r.err;
    EXPECT_LT(r.code, 128) << "crashed: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("toponav: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(cases[i].file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("Permission denied"), std::string::npos) << r.err;
    EXPECT_EQ(listing(), before) << "something was written";
    std::string line = shown(r.err, D);
    table += "| " + cases[i].input + " | `" + line + "` |\n";
    // let the next run (and the next test process) remove what this case made
    for (auto it = fs::recursive_directory_iterator(D, fs::directory_options::skip_permission_denied);
         it != fs::recursive_directory_iterator(); ++it)
      fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add);
    fs::permissions(D, fs::perms::owner_all, fs::perm_options::add);
  }
  check_page_table("<!-- unprivileged table: tests/app/test_reliability.cpp -->\n", "<!-- end of unprivileged table -->", table);
}
