// docs/reliability.md, row by row: each malformed or hostile input is given to the command a user
// would run, which must exit non-zero without crashing, print one line naming the file (or flag)
// and the problem, and leave nothing written or half-written. The rows are in
// tests/app/reliability/rows_*.cpp by concern; the test runs them in the page's order, writes the
// table it checked and compares it with the one in docs/reliability.md, so the page cannot drift:
//   TOPONAV_UPDATE_DOCS=1 ./build/tests/toponav_tests --gtest_filter='Reliability.*'
// rewrites that table from the messages actually printed.
#include <gtest/gtest.h>

#include <cstdlib>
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
  const fs::path page = fs::path(TOPONAV_SOURCE_DIR) / "docs" / "reliability.md";
  const std::string begin = "<!-- table: tests/app/test_reliability.cpp -->\n", end = "<!-- end of table -->";
  std::string doc = read(page);
  const size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos) << page;
  ASSERT_NE(b, std::string::npos) << page;
  if (std::getenv("TOPONAV_UPDATE_DOCS")) {
    doc.replace(a + begin.size(), b - a - begin.size(), table);
    std::ofstream(page, std::ios::binary) << doc;
    return;
  }
  const bool same = doc.substr(a + begin.size(), b - a - begin.size()) == table;
  EXPECT_TRUE(same) << "docs/reliability.md's table is not what the commands print (TOPONAV_UPDATE_DOCS=1 rewrites it); "
                       "the table printed:\n" << table;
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
