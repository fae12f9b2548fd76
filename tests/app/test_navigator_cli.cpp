// train navigator and eval --navigator through the CLI: a tiny student-forcing run at viewpoint
// level lowers its loss and runs as the agent's navigator on held-out episodes (ending better than
// the random agent; with P* and M that says more about the rules than about the net — the learning
// itself is tested at room level, tests/engine/test_room_navigation.cpp, without rules);
// metrics.json names it; a corrupt weight file is a one-line error; the room level trains on the
// same buildings' room graphs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "models/navigator_net.h"
#include "tests/app/cli_run.h"

namespace fs = std::filesystem;

namespace {
toponav::test::CliRun run(const std::string& args) { return toponav::test::run_toponav("navigator_cli", args); }

std::vector<double> epoch_losses(const std::string& err) {
  std::vector<double> out;
  const std::regex re("epoch [0-9]+/[0-9]+ loss ([0-9.]+)");
  for (auto it = std::sregex_iterator(err.begin(), err.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod((*it)[1].str()));
  return out;
}

double sr_of(const fs::path& results) {
  std::ifstream f(results / "metrics.json");
  return nlohmann::json::parse(f)["sr"].get<double>();
}
}  // namespace

TEST(NavigatorCli, StudentForcingLowersTheLossAndTheNavigatorBeatsRandom) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "navigator_cli" / "viewpoint";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(run("gen --split train --count 2 --seed 3 --quiet --out " + (dir / "train").string()).code, 0);
  ASSERT_EQ(run("gen --split test --count 1 --seed 5 --quiet --out " + (dir / "test").string()).code, 0);
  ASSERT_EQ(run("episodes --buildings " + (dir / "test").string() + " --task area --count 20 --seed 0 --out " + (dir / "e.json").string()).code, 0);
  const toponav::test::CliRun t = run("train navigator --buildings " + (dir / "train").string() +
                                      " --agent G,P*,M --count 60 --epochs 3 --out " + (dir / "nav.tnw").string());
  ASSERT_EQ(t.code, 0) << t.err;
  const std::vector<double> loss = epoch_losses(t.err);
  ASSERT_EQ(loss.size(), 3u) << t.err;
  EXPECT_LT(loss.back(), loss.front());
  EXPECT_TRUE(fs::exists(dir / "nav_loss.png"));
  const std::string eval = "eval --buildings " + (dir / "test").string() + " --episodes " + (dir / "e.json").string() + " --quiet ";
  ASSERT_EQ(run(eval + "--agent G,P*,M --navigator " + (dir / "nav.tnw").string() + " --out " + (dir / "learned").string()).code, 0);
  ASSERT_EQ(run(eval + "--agent random --out " + (dir / "random").string()).code, 0);
  EXPECT_GT(sr_of(dir / "learned"), sr_of(dir / "random"));
  std::ifstream m(dir / "learned" / "metrics.json");
  const std::string metrics((std::istreambuf_iterator<char>(m)), {});
  EXPECT_NE(metrics.find("learned navigator"), std::string::npos);
  // a corrupt weight file: one line naming it, nothing written
  { std::ofstream(dir / "bad.tnw") << "not a weight file"; }
  const toponav::test::CliRun bad = run(eval + "--agent G,P*,M --navigator " + (dir / "bad.tnw").string() + " --out " + (dir / "bad").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("bad.tnw"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad" / "metrics.json"));
  // the room level on the same buildings' room graphs
  const toponav::test::CliRun room = run("train navigator --level room --buildings " + (dir / "train").string() +
                                         " --agent P*,M --epochs 2 --out " + (dir / "room.tnw").string());
  ASSERT_EQ(room.code, 0) << room.err;
  EXPECT_EQ(epoch_losses(room.err).size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "room.tnw"));
  // ... and residual on rule_dfs_prior's type prior, which the file says
  const toponav::test::CliRun residual = run("train navigator --level room --residual --buildings " + (dir / "train").string() +
                                             " --agent P*,M --epochs 1 --out " + (dir / "room_residual.tnw").string());
  ASSERT_EQ(residual.code, 0) << residual.err;
  EXPECT_TRUE(toponav::models::NavigatorNet::load(dir / "room_residual.tnw").config().residual);
  EXPECT_FALSE(toponav::models::NavigatorNet::load(dir / "room.tnw").config().residual);
}
