// outcomes.csv / metrics.csv: round trips against the JSON files of the same run, quoting,
// unreachable distances, and one-line errors on malformed files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "engine/geodesic.h"
#include "engine/metrics.h"
#include "engine/results_csv.h"
#include "sim/error.h"

using namespace toponav;
using namespace toponav::engine;
namespace fs = std::filesystem;

namespace {

fs::path dir() {
  static const fs::path d = [] {
    const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / ("csv_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::vector<Outcome> sample_outcomes() {
  Outcome a;
  a.instr_id = "p0_0";
  a.success = true, a.oracle_success = true, a.stopped = true, a.grounded = true;
  a.stop_viewpoint = "v12", a.stop_region = 3, a.stop_type = 'b', a.goal = 'b';
  a.steps = 7, a.path_length = 12.3456789012345678, a.shortest_to_stop_region = 10.1, a.shortest_to_goal = 9.9;
  a.nav_error = 0.0;
  Outcome b;  // a failure with awkward text and an unreachable goal
  b.instr_id = "odd, \"quoted\"\nid";
  b.stop_viewpoint = "v,1", b.stop_region = -1, b.stop_type = 0, b.goal = 'k', b.goal_object = 42;
  b.steps = 15, b.path_length = 1e-7, b.shortest_to_stop_region = kUnreachable, b.shortest_to_goal = kUnreachable;
  b.nav_error = kUnreachable;
  b.tags = {"wrong_room_stop", "timeout"};
  return {a, b};
}

void expect_same(const Outcome& x, const Outcome& y) {
  EXPECT_EQ(x.instr_id, y.instr_id);
  EXPECT_EQ(x.success, y.success);
  EXPECT_EQ(x.oracle_success, y.oracle_success);
  EXPECT_EQ(x.stopped, y.stopped);
  EXPECT_EQ(x.stop_viewpoint, y.stop_viewpoint);
  EXPECT_EQ(x.stop_region, y.stop_region);
  EXPECT_EQ(x.stop_type, y.stop_type);
  EXPECT_EQ(x.goal, y.goal);
  EXPECT_EQ(x.goal_object, y.goal_object);
  EXPECT_EQ(x.steps, y.steps);
  EXPECT_EQ(x.path_length, y.path_length);  // exact: shortest round-trip form
  EXPECT_EQ(x.shortest_to_stop_region, y.shortest_to_stop_region);
  EXPECT_EQ(x.shortest_to_goal, y.shortest_to_goal);
  EXPECT_EQ(x.nav_error, y.nav_error);
  EXPECT_EQ(x.grounded, y.grounded);
  EXPECT_EQ(x.tags, y.tags);
}

void write(const fs::path& f, const std::string& text) { toponav::write_file_atomically(f, text); }

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const sim::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ResultsCsv, OutcomesRoundTripExactly) {
  const auto in = sample_outcomes();
  save_outcomes_csv(in, dir() / "outcomes.csv");
  const auto out = load_outcomes_csv(dir() / "outcomes.csv");
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) expect_same(in[i], out[i]);
}

TEST(ResultsCsv, OutcomesFileIsPlainCsvAPersonCanRead) {
  save_outcomes_csv(sample_outcomes(), dir() / "plain.csv");
  const auto rows = parse_csv([] {
    std::ifstream f(dir() / "plain.csv");
    return std::string(std::istreambuf_iterator<char>(f), {});
  }(), "plain.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], kOutcomeColumns);
  EXPECT_EQ(rows[1][0], "p0_0");
  EXPECT_EQ(rows[1][1], "1");                    // success
  EXPECT_EQ(rows[1][15].rfind("0.818", 0), 0u) << rows[1][15];  // spl_term ℓ/max(ℓ, p) = 10.1/12.345…
  EXPECT_EQ(rows[2][0], "odd, \"quoted\"\nid");   // quoted field survives commas, quotes, line breaks
  EXPECT_EQ(rows[2][6], "-");                    // no stop region
  EXPECT_EQ(rows[2][11], "");                    // unreachable
  EXPECT_EQ(rows[2][15], "0");                   // failure: no SPL
  EXPECT_EQ(rows[2][16], "wrong_room_stop;timeout");
}

TEST(ResultsCsv, MetricsRoundTripIncludingConfusionTagsAndSlots) {
  Metrics m = aggregate(sample_outcomes());
  m.prediction_next_room_accuracy = 62.5;
  const std::map<std::string, std::string> slots = {{"agent", "G,P,M"}, {"prediction", "cggn(predictor.tnw)"}};
  save_metrics_csv(m, slots, dir() / "metrics.csv");
  const MetricsFile r = load_metrics_csv(dir() / "metrics.csv");
  EXPECT_EQ(r.metrics.episodes, 2);
  EXPECT_EQ(r.metrics.sr, m.sr);
  EXPECT_EQ(r.metrics.spl, m.spl);
  EXPECT_EQ(r.metrics.wrong_room_stop_rate, m.wrong_room_stop_rate);
  EXPECT_EQ(r.metrics.nav_error, m.nav_error);
  EXPECT_EQ(r.metrics.prediction_next_room_accuracy, m.prediction_next_room_accuracy);
  EXPECT_EQ(r.metrics.stop_confusion, m.stop_confusion);
  EXPECT_EQ(r.metrics.tags, m.tags);
  EXPECT_EQ(r.slots, slots);
  EXPECT_EQ(r.metrics.stop_confusion.at('k').at('-'), 1);  // no stop region
}

TEST(ResultsCsv, MalformedFilesAreOneLineErrorsNamingFileAndLine) {
  const fs::path f = dir() / "bad.csv";
  save_outcomes_csv(sample_outcomes(), f);
  std::string text;
  {
    std::ifstream in(f);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  write(f, text.substr(0, text.find('\n') + 1) + "p1,1,0\n");
  EXPECT_NE(error_of([&] { load_outcomes_csv(f); }).find("bad.csv: line 2: 3 fields"), std::string::npos);
  write(f, "a,b\n");
  EXPECT_NE(error_of([&] { load_outcomes_csv(f); }).find("line 1: not the outcomes.csv header"), std::string::npos);
  write(f, "metric,value\n\"sr,1\n");
  EXPECT_NE(error_of([&] { load_metrics_csv(f); }).find("line 2: unterminated quote"), std::string::npos);
  write(f, "metric,value\nsr,nan\n");
  EXPECT_NE(error_of([&] { load_metrics_csv(f); }).find("line 2: \"nan\" is not a finite number"), std::string::npos);
  write(f, "metric,value\nepisodes,2\nsr,\n");
  EXPECT_NE(error_of([&] { load_metrics_csv(f); }).find("line 3: \"sr\" is empty"), std::string::npos)
      << error_of([&] { load_metrics_csv(f); });
  write(f, "metric,value\nbogus,1\n");
  EXPECT_NE(error_of([&] { load_metrics_csv(f); }).find("unknown metric \"bogus\""), std::string::npos);
  EXPECT_NE(error_of([&] { load_metrics_csv(dir()); }).find("is a folder"), std::string::npos);
  for (const std::string& e : {error_of([&] { load_outcomes_csv(dir() / "missing.csv"); })})
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}
