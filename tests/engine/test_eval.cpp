// toponav eval end to end: results directory, determinism across thread counts, bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <atomic>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "app/commands.h"
#include "sim/error.h"
#include "engine/episode.h"
#include "engine/eval_run.h"
#include "engine/evaluation.h"
#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "tests/core/error_of.h"
#include "engine/geodesic.h"
#include "engine/results_io.h"
#include "engine/results_csv.h"
#include "engine/trace.h"
#include "sim/building_io.h"
#include "sim/procgen/generator.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav;
using namespace toponav::engine;
namespace fs = std::filesystem;

namespace {

const fs::path& fixture() {
  static const fs::path root = [] {
    // per process: ctest runs the tests of this file in parallel processes
    const fs::path r = fs::path(TOPONAV_TEST_OUTPUT) / ("eval_" + std::to_string(::getpid())) / "buildings";
    fs::remove_all(r);
    fs::create_directories(r);
    for (int k = 0; k < 2; ++k) {
      const sim::Building b = sim::generate_building("test", 31, k, toponav::test::fixture_furniture());
      sim::write_building(b, r / b.id);
    }
    return r;
  }();
  return root;
}

fs::path episodes_file() {
  const fs::path f = fixture().parent_path() / "episodes.json";
  if (fs::exists(f)) return f;
  std::vector<Episode> eps;
  int n = 0;
  for (const auto& d : fs::directory_iterator(fixture())) {
    const sim::Building b = sim::load_building(d.path(), false);
    for (char goal : {'k', 'b', 'a', 'h', 'o'}) {
      const auto goals = viewpoints_of_type(b.nav, goal);
      if (goals.empty()) continue;
      for (int s = 0; s < b.nav.size(); s += 9) {
        if (b.nav.viewpoints[s].region_code == goal) continue;
        Episode e;
        e.scan = b.id;
        e.path_id = "p" + std::to_string(n++);
        e.heading = 0.3 * s;
        e.instructions = {"go to the room", "find the room"};
        e.goal_region_label = goal;
        for (int v : shortest_path(b.nav, s, goals)) e.path.push_back(b.nav.viewpoints[v].id);
        if (!e.path.empty()) eps.push_back(e);
      }
    }
  }
  save_episodes(eps, f);
  return f;
}

std::string read_file(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) {
      std::ifstream in(e.path(), std::ios::binary);
      out[fs::relative(e.path(), root).string()] = {std::istreambuf_iterator<char>(in), {}};
    }
  return out;
}

EvalConfig config(const std::string& spec, int threads, const fs::path& out) {
  EvalConfig c;
  c.buildings = fixture();
  c.episodes = episodes_file();
  c.agent.spec = AgentSpec::parse(spec);
  c.agent.seed = 3;
  c.predictor = make_type_markov_predictor(TypeMarkovTable{});
  c.threads = threads;
  c.out = out;
  return c;
}

}  // namespace

TEST(Eval, WritesTheResultsDirectory) {
  const fs::path out = fixture().parent_path() / "results_gpm";
  const EvalSummary s = run_eval(config("G,P~,M", 2, out));
  EXPECT_GT(s.entries, 20);
  std::set<std::string> listing;  // exactly DESIGN's files: the run's scratch (its spill) is gone
  for (const auto& e : fs::directory_iterator(out)) listing.insert(e.path().filename().string());
  EXPECT_EQ(listing, (std::set<std::string>{"metrics.csv", "metrics.json", "outcomes.csv", "outcomes.json",
                                            "results.json", "run.json", "traces"}));
  {  // the CSV twins hold what the JSON files hold
    const auto json_rows = load_outcomes(out / "outcomes.json"), csv_rows = load_outcomes_csv(out / "outcomes.csv");
    ASSERT_EQ(csv_rows.size(), json_rows.size());
    for (size_t i = 0; i < csv_rows.size(); ++i) {
      EXPECT_EQ(csv_rows[i].instr_id, json_rows[i].instr_id);
      EXPECT_EQ(csv_rows[i].success, json_rows[i].success);
      EXPECT_EQ(csv_rows[i].path_length, json_rows[i].path_length);
      EXPECT_EQ(csv_rows[i].nav_error, json_rows[i].nav_error);
      EXPECT_EQ(csv_rows[i].tags, json_rows[i].tags);
    }
    const auto mj = load_metrics(out / "metrics.json"), mc = load_metrics_csv(out / "metrics.csv");
    EXPECT_EQ(mc.metrics.sr, mj.metrics.sr);
    EXPECT_EQ(mc.metrics.spl, mj.metrics.spl);
    EXPECT_EQ(mc.metrics.stop_confusion, mj.metrics.stop_confusion);
    EXPECT_EQ(mc.slots, mj.slots);
  }
  int traces = 0;
  for (const auto& e : fs::directory_iterator(out / "traces")) {
    EXPECT_EQ(e.path().extension(), ".json");
    ++traces;
  }
  EXPECT_EQ(traces, s.entries);
  const auto results = load_results(out / "results.json");
  ASSERT_EQ(static_cast<int>(results.size()), s.entries);
  // every hop of a trajectory is an unobstructed edge (or a repeat)
  std::map<std::string, sim::Building> bs;
  for (const auto& d : fs::directory_iterator(fixture())) bs.emplace(d.path().filename().string(), sim::load_building(d.path(), false));
  const auto eps = load_episodes(episodes_file());
  for (const auto& r : results) {
    const std::string pid = r.instr_id.substr(0, r.instr_id.rfind('_'));
    const Episode* e = nullptr;
    for (const auto& x : eps)
      if (x.path_id == pid) e = &x;
    ASSERT_NE(e, nullptr);
    const auto& g = bs.at(e->scan).nav;
    EXPECT_EQ(r.trajectory.front().viewpoint, e->start());
    for (size_t i = 1; i < r.trajectory.size(); ++i) {
      const int a = *g.find(r.trajectory[i - 1].viewpoint), b = *g.find(r.trajectory[i].viewpoint);
      EXPECT_TRUE(a == b || g.unobstructed[a][b]) << r.instr_id;
    }
    EXPECT_LE(static_cast<int>(r.trajectory.size()) - 1, 15);
  }
  const auto m = load_metrics(out / "metrics.json");
  EXPECT_EQ(m.metrics.episodes, s.entries);
  EXPECT_EQ(m.slots.at("agent"), "G,P~,M");
  EXPECT_NE(m.slots.at("perception").find("noisy-oracle"), std::string::npos);
  EXPECT_NE(m.slots.at("prediction").find("type-markov"), std::string::npos);
  // the traces load and replay their trajectories
  const Trace t = load_trace(out / "traces" / (results.front().instr_id + ".json"));
  EXPECT_EQ(t.trajectory.size(), results.front().trajectory.size());
  EXPECT_EQ(fs::path(t.buildings_root), fs::absolute(fixture()).lexically_normal());
}

TEST(Eval, SameSeedSameBytesWhateverTheThreads) {
  const fs::path a = fixture().parent_path() / "det_1", b = fixture().parent_path() / "det_2";
  run_eval(config("G,P~", 1, a));
  run_eval(config("G,P~", 2, b));
  const auto ta = tree(a), tb = tree(b);
  ASSERT_FALSE(ta.empty());
  EXPECT_TRUE(ta == tb);
  const fs::path c = fixture().parent_path() / "det_random";
  run_eval(config("random", 2, c));
  run_eval(config("random", 1, a));
  EXPECT_TRUE(tree(a) == tree(c));
}

TEST(Eval, OracleAgentBeatsRandom) {
  const auto oracle = run_eval(config("G*,P*,M", 2, fixture().parent_path() / "oracle"));
  const auto random = run_eval(config("random", 2, fixture().parent_path() / "random"));
  EXPECT_GT(oracle.metrics.sr, random.metrics.sr + 20.0);
  EXPECT_GE(oracle.metrics.sr, 70.0);
}

TEST(Eval, BadEpisodesFileIsAOneLineErrorAndWritesNothing) {
  const fs::path bad = fixture().parent_path() / "bad_episodes.json";
  std::ofstream(bad) << "[{\"scan\": \"nowhere\", \"path_id\": \"x\"";
  const fs::path out = fixture().parent_path() / "never";
  fs::remove_all(out);
  EvalConfig c = config("G,P~,M", 1, out);
  c.episodes = bad;
  EXPECT_THROW(run_eval(c), sim::Error);
  EXPECT_FALSE(fs::exists(out));
  const std::string cmd = std::string(TOPONAV_BINARY) + " eval --buildings " + fixture().string() + " --episodes " +
                          bad.string() + " --agent G,P~,M --out " + out.string() + " 2>" + (out.string() + ".err");
  EXPECT_NE(std::system(cmd.c_str()), 0);
  std::ifstream err(out.string() + ".err");
  std::string text((std::istreambuf_iterator<char>(err)), {});
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_NE(text.find(bad.string()), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
  const std::string cmd2 = std::string(TOPONAV_BINARY) + " eval --buildings " + fixture().string() + " --episodes " +
                           episodes_file().string() + " --agent G,X --out " + out.string() + " 2>/dev/null";
  EXPECT_NE(std::system(cmd2.c_str()), 0);
}

namespace {
/// Runs `eps` (saved as NAME.json) and returns the error: it must come before any episode runs,
/// name the file and leave no output.
std::string refused_before_any_run(const std::vector<Episode>& eps, const std::string& name) {
  const fs::path bad = fixture().parent_path() / (name + ".json");
  save_episodes(eps, bad);
  const fs::path out = fixture().parent_path() / ("never_" + name);
  fs::remove_all(out);
  EvalConfig c = config("G*,P*,M", 1, out);
  c.episodes = bad;
  int ran = 0;
  c.progress = [&](int, int) { ++ran; };
  const std::string m = toponav::test::error_of([&] { run_eval(c); });
  EXPECT_NE(m.find(bad.string()), std::string::npos) << m;
  EXPECT_EQ(ran, 0) << "episodes ran before the bad entry was found";
  EXPECT_FALSE(fs::exists(out));
  return m;
}
}  // namespace

TEST(Eval, ABadEntryAnywhereFailsBeforeAnyEpisodeRuns) {
  // the last entry names a viewpoint the building lacks: the run fails before the first episode
  std::vector<Episode> eps = load_episodes(episodes_file());
  ASSERT_GT(eps.size(), 5u);
  eps.back().path.front() = "no_such_viewpoint";
  const std::string m = refused_before_any_run(eps, "late_bad");
  EXPECT_NE(m.find("episode " + eps.back().path_id + ": start viewpoint no_such_viewpoint is not in building"), std::string::npos) << m;
}

// An episode's path is a walk: each hop repeats a viewpoint or follows a navigable edge (as DESIGN's
// trajectories). A path jumping between two viewpoints that share no edge was accepted and drawn
// as the reference route. Real REVERIE val-seen paths (2,621 hops) all are walks.
TEST(Eval, APathThatJumpsBetweenViewpointsIsRefusedBeforeAnyEpisodeRuns) {
  std::vector<Episode> eps = load_episodes(episodes_file());
  Episode& e = eps.back();
  const sim::NavGraph g = sim::load_nav_graph(fixture() / e.scan, e.scan);
  const int start = *g.find(e.start());
  const std::vector<int> nb = g.neighbours(start);
  int far = -1;
  for (int v = 0; v < static_cast<int>(g.viewpoints.size()) && far < 0; ++v)
    if (v != start && g.viewpoints[static_cast<size_t>(v)].included && std::find(nb.begin(), nb.end(), v) == nb.end()) far = v;
  ASSERT_GE(far, 0);
  e.path = {e.start(), e.start(), g.viewpoints[static_cast<size_t>(far)].id};  // a repeat is fine; the jump is not
  const std::string m = refused_before_any_run(eps, "jump");
  EXPECT_NE(m.find("episode " + e.path_id + ": path viewpoints 1 and 2 (" + e.start() + ", " +
                   g.viewpoints[static_cast<size_t>(far)].id + ") are not joined by a navigable edge of building " + e.scan),
            std::string::npos)
      << m;
}

TEST(Eval, FilesAUserPutIntoTheResultsFolderDuringARunAreNeverReplaced) {
  // cmd_eval checks --out before the run; run_eval checks again right before its one rename,
  // so a file that appeared meanwhile (here: before run_eval, after that first check) survives.
  const fs::path out = fixture().parent_path() / "results_user_file";
  fs::remove_all(out);
  const EvalSummary first = run_eval(config("G*,P*,M", 2, out));  // toponav's own output
  ASSERT_GT(first.entries, 0);
  { std::ofstream(out / "notes.txt") << "mine"; }
  try {
    run_eval(config("G*,P*,M", 2, out));
    FAIL() << "replaced a folder holding a user's file";
  } catch (const toponav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("notes.txt"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "metrics.json"));  // the earlier run is still there
  size_t left = 0;  // no staging folder left beside it
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    left += e.path().filename().string().find(".results_user_file.tmp") == 0;
  EXPECT_EQ(left, 0u);
  EvalConfig forced = config("G*,P*,M", 2, out);
  forced.force = true;
  EXPECT_NO_THROW(run_eval(forced));
}

namespace {

size_t staging_leftovers(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += toponav::is_temp_name(e.path().filename().string());
  return n;
}

}  // namespace

TEST(EvalShards, ShardsParseAndCoverTheEntriesOnce) {
  EXPECT_EQ(parse_shard("0/1"), std::make_pair(0, 1));
  EXPECT_EQ(parse_shard("3/4"), std::make_pair(3, 4));
  for (const char* bad : {"4/4", "1", "-1/4", "a/b", "1/0", "1/4/2", "/4", "1/"})
    EXPECT_NE(toponav::test::error_of([&] { parse_shard(bad); }).find(std::string("--shard ") + bad), std::string::npos) << bad;
  for (int n : {1, 2, 3, 7, 10})
    for (int entries : {0, 1, 5, 194, 1001}) {
      int expect = 0;
      for (int i = 0; i < n; ++i) {
        const auto [a, b] = shard_range(entries, i, n);
        EXPECT_EQ(a, expect);
        EXPECT_LE(b - a, entries / n + 1);
        EXPECT_GE(b - a, entries / n);
        expect = b;
      }
      EXPECT_EQ(expect, entries);
    }
}

// More shards than entries: the empty ones scored "SR 0.0" over 0 episodes, which reads as every
// entry failed. A mean over no entries is null in metrics.json (NaN in memory), and the shards
// still merge into exactly the whole run.
TEST(EvalShards, AnEmptyShardScoresNothingAndStillMerges) {
  const fs::path root = fixture().parent_path() / "empty_shards";
  fs::remove_all(root);
  const EvalSummary whole = run_eval(config("G*,P*,M", 1, root / "whole"));
  const int n = whole.entries + 2;
  std::vector<fs::path> shards;
  int empty = 0;
  for (int i = 0; i < n; ++i) {
    EvalConfig c = config("G*,P*,M", 1, root / ("s" + std::to_string(i)));
    c.shard = i;
    c.shards = n;
    const EvalSummary s = run_eval(c);
    shards.push_back(c.out);
    if (s.entries > 0) continue;
    ++empty;
    EXPECT_TRUE(std::isnan(s.metrics.sr)) << s.metrics.sr;
    std::ifstream in(c.out / "metrics.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["episodes"], 0);
    for (const char* k : {"sr", "osr", "spl", "spl_nearest", "rgs", "rgspl", "nav_error"}) EXPECT_TRUE(j[k].is_null()) << k;
    const Metrics back = load_metrics(c.out / "metrics.json").metrics;  // read back as no mean, not as 0 or unreachable
    EXPECT_TRUE(std::isnan(back.spl));
    EXPECT_TRUE(std::isnan(back.nav_error)) << back.nav_error;
  }
  EXPECT_EQ(empty, 2);
  const Metrics m = merge_results(shards, root / "merged", false);
  EXPECT_EQ(m.sr, whole.metrics.sr);
  EXPECT_TRUE(tree(root / "whole") == tree(root / "merged")) << "merged shards differ from the whole run";
  // a run of entries keeps numbers: null is refused there
  std::ifstream in(root / "whole" / "metrics.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["sr"] = nullptr;
  std::ofstream(root / "bad_metrics.json") << j.dump(1);
  EXPECT_NE(toponav::test::error_of([&] { load_metrics(root / "bad_metrics.json"); }).find("\"sr\""), std::string::npos);
}

TEST(EvalRunFile, ViewEvidenceIsZeroForOraclePerceptionAndCheckedWhenRead) {
  const fs::path root = fixture().parent_path() / "run_view_evidence";
  fs::remove_all(root);
  EvalConfig c = config("G,P~,M", 1, root / "run");
  c.agent.view_evidence = 0.5;  // weighs only the learned perception's views
  run_eval(c);
  const fs::path file = root / "run" / "run.json";
  EXPECT_EQ(load_eval_run(file).view_evidence, 0.0) << "an oracle run records 0: its shards and resumption do not hang on it";
  nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
  ASSERT_TRUE(j.contains("view_evidence"));
  const auto with = [&](const nlohmann::json& v) {
    nlohmann::json k = j;
    if (v.is_null()) k.erase("view_evidence");
    else k["view_evidence"] = v;
    const fs::path f = root / "edited.json";
    std::ofstream(f, std::ios::trunc) << k.dump();
    return f;
  };
  EXPECT_EQ(load_eval_run(with(nullptr)).view_evidence, 0.0) << "a run.json before the field";
  // a learned run of another β is another run: --resume and merge refuse it by this difference
  EvalRun a = load_eval_run(file), b = a;
  b.view_evidence = 2.5;
  EXPECT_EQ(run_difference(a, b, "A", "B"), "--view-evidence 0 in A, 2.5 in B");
  EXPECT_EQ(run_difference(a, a, "A", "A"), "");
  EXPECT_EQ(load_eval_run(with(0.75)).view_evidence, 0.75);
  for (const nlohmann::json& bad : {nlohmann::json("0.75"), nlohmann::json(-1), nlohmann::json(11), nlohmann::json(true)}) {
    const std::string e = toponav::test::error_of([&] { load_eval_run(with(bad)); });
    EXPECT_NE(e.find("edited.json"), std::string::npos) << bad.dump() << ": " << e;
    EXPECT_NE(e.find("\"view_evidence\" is not a number in [0, 10]"), std::string::npos) << bad.dump() << ": " << e;
  }
}

TEST(EvalShards, ShardsMergeIntoExactlyTheFilesOfTheWholeRun) {
  const fs::path root = fixture().parent_path() / "shards";
  fs::remove_all(root);
  const EvalSummary whole = run_eval(config("G,P~,M", 2, root / "whole"));
  std::vector<fs::path> shards;
  int entries = 0;
  for (int i = 0; i < 3; ++i) {
    EvalConfig c = config("G,P~,M", 1 + i % 2, root / ("s" + std::to_string(i)));
    c.shard = i;
    c.shards = 3;
    entries += run_eval(c).entries;
    shards.push_back(c.out);
  }
  EXPECT_EQ(entries, whole.entries);
  EXPECT_EQ(load_eval_run(shards[1] / "run.json").first, shard_range(whole.entries, 1, 3).first);
  const std::vector<fs::path> shuffled = {shards[2], shards[0], shards[1]};
  const Metrics m = merge_results(shuffled, root / "merged", false);
  EXPECT_EQ(m.sr, whole.metrics.sr);
  const auto a = tree(root / "whole"), b = tree(root / "merged");
  ASSERT_GT(a.size(), 6u);
  EXPECT_TRUE(a == b) << "merged shards differ from the whole run";
  EXPECT_TRUE(load_eval_run(root / "merged" / "run.json").complete);

  using toponav::test::error_of;
  // a shard missing, given twice, or of another run: refused, nothing written
  EXPECT_NE(error_of([&] { merge_results({shards[0], shards[2]}, root / "m2", false); }).find("shard 1/3 missing"), std::string::npos);
  EXPECT_NE(error_of([&] { merge_results({shards[0], shards[1], shards[1]}, root / "m2", false); }).find("shard 1/3 again"),
            std::string::npos);
  EvalConfig other = config("G,P~,M", 2, root / "other");
  other.agent.seed = 4;
  other.shard = 1;
  other.shards = 3;
  run_eval(other);
  EXPECT_NE(error_of([&] { merge_results({shards[0], other.out, shards[2]}, root / "m2", false); }).find("--seed 3 in " + shards[0].string() + ", 4 in this one"),
            std::string::npos);
  EXPECT_NE(error_of([&] { merge_results({root / "whole", fixture()}, root / "m2", false); }).find("no run.json"), std::string::npos);
  // a shard whose trace was cut short, or holds another entry's trace: refused, naming the trace
  {
    const fs::path t = fs::directory_iterator(shards[1] / "traces")->path();
    const fs::path other_trace = fs::directory_iterator(shards[2] / "traces")->path();
    const std::string bytes = read_file(t);
    { std::ofstream(t, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2); }
    const std::string cut = error_of([&] { merge_results(shards, root / "m2", false); });
    EXPECT_NE(cut.find(t.string() + ": malformed JSON"), std::string::npos) << cut;
    fs::copy_file(other_trace, t, fs::copy_options::overwrite_existing);
    const std::string foreign = error_of([&] { merge_results(shards, root / "m2", false); });
    EXPECT_NE(foreign.find(t.string() + ": the trace of"), std::string::npos) << foreign;
    { std::ofstream(t, std::ios::binary | std::ios::trunc) << bytes; }
    EXPECT_FALSE(fs::exists(root / "m2"));
  }
  // a shard run on other buildings (one connectivity file changed): refused, not mixed in
  const fs::path moved = root / "other_buildings";
  fs::copy(fixture(), moved, fs::copy_options::recursive);
  { std::ofstream(sim::list_building_folders(moved).front() / "connectivity.json", std::ios::app) << "\n"; }
  EvalConfig elsewhere = config("G,P~,M", 2, root / "elsewhere");
  elsewhere.buildings = moved;
  elsewhere.shard = 1;
  elsewhere.shards = 3;
  run_eval(elsewhere);
  EXPECT_NE(error_of([&] { merge_results({shards[0], elsewhere.out, shards[2]}, root / "m2", false); }).find("--buildings"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(root / "m2"));
  EXPECT_EQ(staging_leftovers(root), 0u);
}

TEST(EvalResume, AStoppedRunKeepsItsFinishedEntriesAndResumesToTheWholeRunsBytes) {
  const fs::path root = fixture().parent_path() / "resume";
  fs::remove_all(root);
  const EvalSummary whole = run_eval(config("G,P~,M", 2, root / "whole"));
  const fs::path out = root / "stopped";
  auto stopping_after = [&](int n) {
    EvalConfig c = config("G,P~,M", 2, out);
    auto started = std::make_shared<std::atomic<int>>(0);
    c.stop = [started, n] { return (*started)++ >= n; };
    return c;
  };
  // stopped after 7 entries started: they are kept, and nothing reads the folder as a finished run
  try {
    run_eval(stopping_after(7));
    FAIL() << "not stopped";
  } catch (const toponav::Interrupted& e) {
    EXPECT_NE(std::string(e.what()).find("entries finished and kept"), std::string::npos) << e.what();
  }
  const EvalRun stopped = load_eval_run(out / "run.json");
  EXPECT_FALSE(stopped.complete);
  EXPECT_FALSE(fs::exists(out / "results.json"));
  const size_t kept = load_results(out / "partial" / "results.json").size();
  EXPECT_GE(kept, 7u);
  EXPECT_LT(kept, static_cast<size_t>(whole.entries));
  EXPECT_EQ(static_cast<size_t>(std::distance(fs::directory_iterator(out / "traces"), fs::directory_iterator())), kept);
  EXPECT_NE(toponav::test::error_of([&] { load_outcomes(out / "outcomes.json"); }).find("--resume"), std::string::npos);
  EXPECT_EQ(staging_leftovers(root), 0u);

  // another run cannot resume it; a second stop keeps more; the last resume equals the whole run
  EvalConfig wrong = config("G,P~", 2, out);
  wrong.resume = true;
  EXPECT_NE(toponav::test::error_of([&] { run_eval(wrong); }).find("cannot resume"), std::string::npos);
  const fs::path moved = root / "other_buildings";  // the same buildings but one changed file
  fs::copy(fixture(), moved, fs::copy_options::recursive);
  { std::ofstream(sim::list_building_folders(moved).front() / "connectivity.json", std::ios::app) << "\n"; }
  EvalConfig elsewhere = config("G,P~,M", 2, out);
  elsewhere.buildings = moved;
  elsewhere.resume = true;
  EXPECT_NE(toponav::test::error_of([&] { run_eval(elsewhere); }).find("--buildings"), std::string::npos);
  // the same folder through a link: the traces would record two roots, so it is refused too
  const fs::path link = root / "linked_buildings";
  fs::create_directory_symlink(fs::absolute(fixture()), link);
  EvalConfig linked = config("G,P~,M", 2, out);
  linked.buildings = link;
  linked.resume = true;
  const std::string through_link = toponav::test::error_of([&] { run_eval(linked); });
  EXPECT_NE(through_link.find("cannot resume: the stopped run read its buildings from " + fs::absolute(fixture()).lexically_normal().string()),
            std::string::npos) << through_link;
  EvalConfig again = stopping_after(9);
  again.resume = true;
  EXPECT_THROW(run_eval(again), toponav::Interrupted);
  EXPECT_GT(load_results(out / "partial" / "results.json").size(), kept);
  EvalConfig rest = config("G,P~,M", 1, out);
  rest.resume = true;
  rest.buildings = fixture().string() + "/";  // the same folder: the resumed traces' buildings_root had the slash
  {  // a kept trace cut short is refused before any work, naming it; the folder stays as it was
    const fs::path t = fs::directory_iterator(out / "traces")->path();
    const std::string bytes = read_file(t);
    { std::ofstream(t, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 2); }
    const std::string cut = toponav::test::error_of([&] { run_eval(rest); });
    EXPECT_NE(cut.find(t.string() + ": malformed JSON"), std::string::npos) << cut;
    EXPECT_TRUE(fs::exists(out / "partial"));
    { std::ofstream(t, std::ios::binary | std::ios::trunc) << bytes; }
  }
  const EvalSummary resumed = run_eval(rest);
  EXPECT_EQ(resumed.entries, whole.entries);
  EXPECT_GT(resumed.resumed, static_cast<int>(kept));
  EXPECT_TRUE(tree(out) == tree(root / "whole")) << "the resumed run differs from the uninterrupted one";
  EXPECT_NE(toponav::test::error_of([&] { run_eval(rest); }).find("nothing to resume"), std::string::npos);
  EXPECT_EQ(staging_leftovers(root), 0u);
}

TEST(EvalResume, AStopBeforeAnyEntryFinishesWritesNothing) {
  const fs::path out = fixture().parent_path() / "stopped_at_once";
  fs::remove_all(out);
  EvalConfig c = config("G*,P*,M", 2, out);
  c.stop = [] { return true; };
  try {
    run_eval(c);
    FAIL() << "not stopped";
  } catch (const toponav::Interrupted& e) {
    EXPECT_NE(std::string(e.what()).find("nothing written"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(staging_leftovers(out.parent_path()), 0u);
}
