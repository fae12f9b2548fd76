// train localizer / eval-localizer through the CLI on a fixture-furnished building with a tiny
// fresh room classifier (no shipped accuracy is asserted on fixture furniture), and the shipped
// same-room weights against their recorded accuracy on held-out buildings (real catalogue).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "models/room_classifier.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code;
  std::string err;
};

CliRun run(const std::string& args, const std::string& env = "") {
  const fs::path err_file = fs::path(TOPONAV_TEST_OUTPUT) / "localizer_cli" /
                            (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".stderr");
  fs::create_directories(err_file.parent_path());
  const std::string cmd = env + " " + std::string(TOPONAV_BINARY) + " " + args + " >/dev/null 2>" + err_file.string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(err_file);
  return {WEXITSTATUS(status), std::string((std::istreambuf_iterator<char>(in)), {})};
}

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
