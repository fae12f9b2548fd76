// train localizer / eval-localizer through the CLI on a fixture-furnished building with a tiny
// fresh room classifier (no shipped accuracy is asserted on fixture furniture), and the shipped
// same-room weights against their recorded accuracy on held-out buildings (real catalogue).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/app/cli_run.h"
#include "models/room_classifier.h"

namespace fs = std::filesystem;

namespace {

using toponav::test::CliRun;

CliRun run(const std::string& args, const std::string& env = "") { return toponav::test::run_toponav("localizer_cli", args, env); }

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(bytes(p)); }

}  // namespace

TEST(LocalizerCli, TrainsDeterministicallyDrawsTheCurveAndEvaluates) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "localizer_cli" / "tiny";
  fs::remove_all(dir);
  fs::create_directories(dir);
  toponav::models::RoomClassifierConfig c;
  c.width = 64;
  c.height = 32;
  c.channels = {8, 16};
  toponav::models::RoomClassifier(c, 5).save(dir / "rc.tnw");
  ASSERT_EQ(run("gen --split train --count 1 --seed 0 --quiet --out " + (dir / "b").string()).code, 0);
  const std::string train = "train localizer --buildings " + (dir / "b").string() + " --classifier " +
                            (dir / "rc.tnw").string() + " --seed 3 --out ";
  const CliRun a = run(train + (dir / "a.tnw").string());
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(run(train + (dir / "b.tnw").string()).code, 0);
  EXPECT_EQ(bytes(dir / "a.tnw"), bytes(dir / "b.tnw"));
  EXPECT_TRUE(fs::exists(dir / "a_loss.png"));
  EXPECT_NE(a.err.find("epoch 12/12"), std::string::npos) << a.err;  // progress
  // --quiet: the same weights, and only the last line (what was written where)
  const CliRun q = run(train + (dir / "q.tnw").string() + " --quiet");
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_EQ(bytes(dir / "a.tnw"), bytes(dir / "q.tnw"));
  EXPECT_EQ(std::count(q.err.begin(), q.err.end(), '\n'), 1) << q.err;
  EXPECT_NE(q.err.find("q.tnw"), std::string::npos) << q.err;
  const CliRun e = run("eval-localizer --buildings " + (dir / "b").string() + " --classifier " + (dir / "rc.tnw").string() +
                       " --weights " + (dir / "a.tnw").string() + " --out " + (dir / "m.json").string());
  ASSERT_EQ(e.code, 0) << e.err;
  const auto m = read_json(dir / "m.json");
  EXPECT_GT(m["pairs"].get<int>(), 0);
  EXPECT_GE(m["same_room_accuracy"].get<double>(), 0.0);
  // a corrupt same-room file: one line naming it, nothing written
  std::ofstream(dir / "bad.tnw") << "TOPONAVW garbage";
  const CliRun bad = run("eval-localizer --buildings " + (dir / "b").string() + " --classifier " + (dir / "rc.tnw").string() +
                         " --weights " + (dir / "bad.tnw").string() + " --out " + (dir / "never.json").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_NE(bad.err.find((dir / "bad.tnw").string()), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "never.json"));
}

TEST(LocalizerCli, ShippedWeightsReachRecordedAccuracyOnHeldOutBuildings) {
  if (toponav::test::real_furniture_catalogue().empty())
    GTEST_SKIP() << "Debian's furniture catalogue missing (scripts/install-deps.sh installs it)";
  const fs::path check_file = fs::path(TOPONAV_SOURCE_DIR) / "resources/models/same_room.check.json";
  ASSERT_TRUE(fs::exists(check_file)) << "recorded with the shipped weights (resources/models/README.md)";
  const nlohmann::json check = read_json(check_file);
  const std::string env = toponav::test::real_furniture_env();
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "localizer_cli" / "shipped";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string gen = "gen --split " + check["split"].get<std::string>() + " --count " +
                          std::to_string(check["count"].get<int>()) + " --seed " +
                          std::to_string(check["seed"].get<int>()) + " --quiet --out " + (dir / "b").string();
  ASSERT_EQ(run(gen, env).code, 0);
  const CliRun e = run("eval-localizer --buildings " + (dir / "b").string() + " --out " + (dir / "m.json").string(), env);
  ASSERT_EQ(e.code, 0) << e.err;
  const nlohmann::json m = read_json(dir / "m.json");
  EXPECT_EQ(m["pairs"].get<int>(), check["pairs"].get<int>());
  EXPECT_NEAR(m["same_room_accuracy"].get<double>(), check["same_room_accuracy"].get<double>(), check["tolerance"].get<double>());
}
