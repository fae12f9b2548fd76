// experiment ablation through the CLI on one generated building: every row of the paper's table
// is present with DESIGN's keys, each row's results folder and stop-location image exist, and a
// folder toponav did not write is refused before any work.
#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "tests/app/cli_run.h"

namespace fs = std::filesystem;

namespace {
toponav::test::CliRun run(const std::string& args) { return toponav::test::run_toponav("experiment_cli", args); }
}  // namespace

TEST(ExperimentCli, AblationWritesEveryRowItsRunsAndItsImages) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "experiment_cli" / "ablation";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(run("gen --split test --count 1 --seed 3 --quiet --out " + (dir / "b").string()).code, 0);
  ASSERT_EQ(run("episodes --buildings " + (dir / "b").string() + " --task area --count 2 --seed 0 --out " + (dir / "e.json").string()).code, 0);
  const std::string cmd = "experiment ablation --buildings " + (dir / "b").string() + " --episodes " + (dir / "e.json").string() +
                          " --quiet --out ";
  const toponav::test::CliRun r = run(cmd + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream f(dir / "out" / "table.json");
  const nlohmann::json t = nlohmann::json::parse(f);
  ASSERT_EQ(t["rows"].size(), toponav::app::ablation_rows().size());
  EXPECT_EQ(t["order"].get<std::vector<std::string>>(), toponav::app::ablation_rows());  // JSON objects lose order
  for (const std::string& row : toponav::app::ablation_rows()) {
    SCOPED_TRACE(row);
    ASSERT_TRUE(t["rows"].contains(row));
    const nlohmann::json& m = t["rows"][row];
    for (const char* k : {"episodes", "sr", "osr", "spl", "rgs", "rgspl", "wrong_room_stop_rate"}) EXPECT_TRUE(m.contains(k)) << k;
    EXPECT_GT(m["episodes"].get<int>(), 0);
    EXPECT_GE(m["sr"].get<double>(), 0.0);
    EXPECT_LE(m["sr"].get<double>(), m["osr"].get<double>() + 1e-9);
    EXPECT_EQ(m["max_steps"].get<int>(), row.find("@50") != std::string::npos ? 50 : 15);
    EXPECT_TRUE(fs::exists(dir / "out" / m["results"].get<std::string>() / "metrics.json"));
    EXPECT_TRUE(t["slots"][row].contains("navigation"));
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "table.md"));
  EXPECT_TRUE(fs::exists(dir / "out" / "stop_confusion" / "G_PS_M_at50.png"));
  // the same command again replaces its own output; a folder with someone else's file is refused
  EXPECT_EQ(run(cmd + (dir / "out").string()).code, 0);
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "mine";
  const toponav::test::CliRun refused = run(cmd + (dir / "mine").string());
  EXPECT_NE(refused.code, 0);
  EXPECT_NE(refused.err.find("notes.txt"), std::string::npos) << refused.err;
  EXPECT_TRUE(fs::exists(dir / "mine" / "notes.txt"));
}

TEST(ExperimentCli, AreaGoalRoomsTrainsAndScoresEveryRow) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "experiment_cli" / "area_goal_rooms";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(run("gen --split train --count 2 --seed 3 --quiet --out " + (dir / "train").string()).code, 0);
  ASSERT_EQ(run("gen --split test --count 1 --seed 5 --quiet --out " + (dir / "eval").string()).code, 0);
  const std::string cmd = "experiment area-goal-rooms --train " + (dir / "train").string() + " --eval " + (dir / "eval").string() +
                          " --epochs 1 --predictor-iterations 3 --max-steps 6 --quiet --out ";
  const toponav::test::CliRun r = run(cmd + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream f(dir / "out" / "table.json");
  const nlohmann::json t = nlohmann::json::parse(f);
  EXPECT_EQ(t["order"].get<std::vector<std::string>>(), toponav::app::area_goal_room_rows());
  ASSERT_EQ(t["rows"].size(), 7u);
  int episodes = -1;
  for (const std::string& row : toponav::app::area_goal_room_rows()) {
    SCOPED_TRACE(row);
    ASSERT_TRUE(t["rows"].contains(row));
    const nlohmann::json& m = t["rows"][row];
    for (const char* k : {"episodes", "sr", "spl"}) EXPECT_TRUE(m.contains(k)) << k;
    if (episodes < 0) episodes = m["episodes"].get<int>();
    EXPECT_EQ(m["episodes"].get<int>(), episodes);  // every row runs the same episodes
    EXPECT_GE(m["sr"].get<double>(), 0.0);
    EXPECT_LE(m["sr"].get<double>(), 100.0);
    EXPECT_LE(m["spl"].get<double>(), m["sr"].get<double>() + 1e-9);
    const bool learned = row != "random" && row != "rule_dfs_prior";
    EXPECT_EQ(fs::exists(dir / "out" / "models" / (row + ".tnw")), learned);
  }
  EXPECT_GT(episodes, 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "models" / "predictor.tnw"));
  EXPECT_TRUE(fs::exists(dir / "out" / "table.md"));
  // a missing flag and a foreign folder are refused in one line
  const toponav::test::CliRun missing = run("experiment area-goal-rooms --eval " + (dir / "eval").string() + " --out " + (dir / "x").string());
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("--train"), std::string::npos) << missing.err;
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "mine";
  const toponav::test::CliRun refused = run(cmd + (dir / "mine").string());
  EXPECT_NE(refused.code, 0);
  EXPECT_TRUE(fs::exists(dir / "mine" / "notes.txt"));
  // a subset of rows, trained by rollout improvement alone: only those rows, no CGGN trained
  const std::string sub = "experiment area-goal-rooms --train " + (dir / "train").string() + " --eval " + (dir / "eval").string() +
                          " --epochs 0 --improve 1 --train-episodes 20 --max-steps 6 --quiet --rows rule_dfs_prior,baseline_star --out ";
  const toponav::test::CliRun rows = run(sub + (dir / "rows").string());
  ASSERT_EQ(rows.code, 0) << rows.err;
  std::ifstream g(dir / "rows" / "table.json");
  const nlohmann::json u = nlohmann::json::parse(g);
  EXPECT_EQ(u["order"].get<std::vector<std::string>>(), (std::vector<std::string>{"rule_dfs_prior", "baseline_star"}));
  EXPECT_EQ(u["rows"].size(), 2u);
  EXPECT_EQ(u["rows"]["rule_dfs_prior"]["sr"], t["rows"]["rule_dfs_prior"]["sr"]);  // the rule is the same in either run
  EXPECT_EQ(u["improve_epochs"].get<int>(), 1);
  EXPECT_TRUE(fs::exists(dir / "rows" / "models" / "baseline_star_improve.png"));
  EXPECT_FALSE(fs::exists(dir / "rows" / "models" / "predictor.tnw"));
  for (const char* bad : {"--rows nope", "--rows baseline,baseline", "--epochs 0"}) {
    SCOPED_TRACE(bad);
    const toponav::test::CliRun b = run("experiment area-goal-rooms --train " + (dir / "train").string() + " --eval " + (dir / "eval").string() +
                                        " --quiet " + bad + " --out " + (dir / "bad").string());
    EXPECT_NE(b.code, 0);
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1) << b.err;
    EXPECT_FALSE(fs::exists(dir / "bad"));
  }
}
