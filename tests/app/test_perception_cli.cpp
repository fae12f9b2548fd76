// train perception / eval-perception through the CLI: a tiny run writes weights, a loss curve and
// the DESIGN.md metrics keys; a corrupt weight file is a one-line error naming it; the shipped
// weights reach their recorded accuracy on two held-out test buildings furnished from Debian's
// real catalogue (the fixture catalogue of the other tests looks different from what they learned).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "models/view_net.h"
#include "tests/app/cli_run.h"

namespace fs = std::filesystem;

namespace {

using toponav::test::CliRun;

CliRun run(const std::string& args, const std::string& env = "") { return toponav::test::run_toponav("perception_cli", args, env); }

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "perception_cli" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

}  // namespace

TEST(PerceptionCli, TinyTrainAndEvalWriteWeightsCurveAndMetrics) {
  const fs::path dir = scratch("tiny");
  ASSERT_EQ(run("gen --split train --count 1 --seed 0 --quiet --out " + (dir / "b").string()).code, 0);
  const fs::path w = dir / "rc.tnw";
  const CliRun t = run("train perception --buildings " + (dir / "b").string() + " --out " + w.string() +
                       " --size 32x16 --width 4,8 --epochs 2 --batch 16 --quiet --report " + (dir / "report.json").string());
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(fs::exists(w));
  EXPECT_TRUE(fs::exists(dir / "rc.loss.png"));
  const nlohmann::json rep = read_json(dir / "report.json");
  EXPECT_GT(rep["train_panoramas"].get<int>(), 10);
  const CliRun e = run("eval-perception --buildings " + (dir / "b").string() + " --weights " + w.string() +
                       " --quiet --out " + (dir / "m.json").string());
  ASSERT_EQ(e.code, 0) << e.err;
  const nlohmann::json m = read_json(dir / "m.json");
  for (const char* k : {"class_avg_top1", "class_avg_top5", "same_room_accuracy", "per_class", "buildings"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_EQ(m["buildings"].get<int>(), 1);
  EXPECT_TRUE(m["same_room_accuracy"].is_null()) << "no same_room.tnw beside " << w;  // documented: null then
  EXPECT_GE(m["class_avg_top5"].get<double>(), m["class_avg_top1"].get<double>());
  EXPECT_TRUE(fs::exists(dir / "m.per_class.png"));
  EXPECT_TRUE(fs::exists(dir / "m.confusion.png"));
}

TEST(PerceptionCli, TrainViewIsDeterministicAndEvalPerceptionScoresItBesideTheClassifier) {
  const fs::path dir = scratch("view");
  ASSERT_EQ(run("gen --split train --count 1 --seed 0 --quiet --out " + (dir / "b").string()).code, 0);
  fs::create_directories(dir / "w");
  const fs::path rc = dir / "w" / "room_classifier.tnw";
  ASSERT_EQ(run("train perception --buildings " + (dir / "b").string() + " --out " + rc.string() +
                " --size 32x16 --width 4,8 --epochs 1 --batch 16 --quiet --cache " + (dir / "cache").string())
                .code,
            0);
  const std::string train = "train view --buildings " + (dir / "b").string() + " --classifier " + rc.string() +
                            " --epochs 2 --seed 1 --cache " + (dir / "cache").string() + " --out ";
  const CliRun a = run(train + (dir / "w" / "view.tnw").string());
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.err.find("epoch 2/2"), std::string::npos) << a.err;
  EXPECT_TRUE(fs::exists(dir / "w" / "view_loss.png"));
  ASSERT_EQ(run(train + (dir / "again.tnw").string() + " --threads 1").code, 0);
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  EXPECT_EQ(bytes(dir / "w" / "view.tnw"), bytes(dir / "again.tnw"));
  // --temperature stores a softmax temperature beside the same weights (the shipped file's 3)
  ASSERT_EQ(run(train + (dir / "soft.tnw").string() + " --temperature 3").code, 0);
  const toponav::models::ViewNet plain = toponav::models::ViewNet::load(dir / "again.tnw"), soft = toponav::models::ViewNet::load(dir / "soft.tnw");
  EXPECT_EQ(plain.temperature(), 1.0f);
  EXPECT_EQ(soft.temperature(), 3.0f);
  toponav::models::Tensor row({1, soft.config().input_dim});
  for (int k = 0; k < soft.config().input_dim; ++k) row.data[static_cast<size_t>(k)] = 0.01f * static_cast<float>(k % 7);
  const toponav::models::Tensor p = plain.probabilities(row), q = soft.probabilities(row);
  double z = 0.0;
  for (float x : p.data) z += std::cbrt(static_cast<double>(x));
  for (size_t k = 0; k < q.data.size(); ++k) EXPECT_NEAR(q.data[k], std::cbrt(static_cast<double>(p.data[k])) / z, 1e-5);
  const CliRun both = run(train + (dir / "both.tnw").string() + " --temperature 3 --calibrate " + (dir / "b").string());
  EXPECT_NE(both.code, 0);
  EXPECT_NE(both.err.find("--temperature and --calibrate both set the softmax temperature"), std::string::npos) << both.err;
  EXPECT_FALSE(fs::exists(dir / "both.tnw"));
  const CliRun e = run("eval-perception --buildings " + (dir / "b").string() + " --weights " + (dir / "w").string() +
                       " --quiet --cache " + (dir / "cache").string() + " --out " + (dir / "m.json").string());
  ASSERT_EQ(e.code, 0) << e.err;
  const nlohmann::json m = read_json(dir / "m.json");
  ASSERT_TRUE(m["view_top1"].is_number()) << m.dump();
  EXPECT_GT(m["view_candidates"].get<int>(), 20);
  EXPECT_GE(m["view_top1"].get<double>(), 0.0);
  EXPECT_LE(m["view_top1"].get<double>(), 100.0);
  EXPECT_LE(m["view_other_room_candidates"].get<int>(), m["view_candidates"].get<int>());
}

TEST(PerceptionCli, CorruptWeightsAreOneLineNamingTheFile) {
  const fs::path dir = scratch("corrupt");
  fs::create_directories(dir);
  const fs::path w = dir / "bad.tnw";
  std::ofstream(w) << "TOPONAVW but not really a weight file";
  const CliRun e = run("eval-perception --buildings " + dir.string() + " --weights " + w.string() + " --out " +
                       (dir / "m.json").string());
  EXPECT_EQ(e.code, 1);
  EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
  EXPECT_NE(e.err.find(w.string()), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(dir / "m.json"));
}

TEST(PerceptionCli, ShippedWeightsReachRecordedAccuracyOnHeldOutBuildings) {
  if (toponav::test::real_furniture_catalogue().empty())
    GTEST_SKIP() << "Debian's furniture catalogue missing (scripts/install-deps.sh installs it)";
  const fs::path check_file = fs::path(TOPONAV_SOURCE_DIR) / "resources/models/room_classifier.check.json";
  ASSERT_TRUE(fs::exists(check_file)) << "written by scripts/docs-perception.sh";
  const nlohmann::json check = read_json(check_file);
  const std::string env = toponav::test::real_furniture_env();
  const fs::path dir = scratch("shipped");
  const std::string gen = "gen --split " + check["split"].get<std::string>() + " --count " +
                          std::to_string(check["count"].get<int>()) + " --seed " +
                          std::to_string(check["seed"].get<int>()) + " --quiet --out " + (dir / "b").string();
  ASSERT_EQ(run(gen, env).code, 0);
  const CliRun e = run("eval-perception --quiet --buildings " + (dir / "b").string() + " --out " + (dir / "m.json").string(), env);
  ASSERT_EQ(e.code, 0) << e.err;
  const nlohmann::json m = read_json(dir / "m.json");
  // On the build that wrote the figures they are met exactly (rendering and inference are
  // deterministic); the tolerances allow a few panoramas to flip on another compiler or ISA.
  EXPECT_NEAR(m["top1"].get<double>(), check["top1"].get<double>(), check["tolerance"].get<double>());
  EXPECT_NEAR(m["class_avg_top1"].get<double>(), check["class_avg_top1"].get<double>(),
              check["class_avg_tolerance"].get<double>());
  EXPECT_GT(m["top1"].get<double>(), 3.0 * 100.0 / 19.0);  // far above chance, whatever the file says
  EXPECT_EQ(m["panoramas"].get<int>(), check["panoramas"].get<int>());
  // The shipped same-room classifier beside it, on pairs of the same panoramas.
  ASSERT_TRUE(m["same_room_accuracy"].is_number()) << m.dump();
  EXPECT_NEAR(m["same_room_accuracy"].get<double>(), check["same_room_accuracy"].get<double>(), check["tolerance"].get<double>());
  // The shipped view model beside it, on every candidate of the same panoramas.
  ASSERT_TRUE(m["view_top1"].is_number()) << m.dump();
  EXPECT_EQ(m["view_candidates"].get<int>(), check["view_candidates"].get<int>());
  EXPECT_NEAR(m["view_top1"].get<double>(), check["view_top1"].get<double>(), check["tolerance"].get<double>());
  EXPECT_GT(m["view_top1_other_room"].get<double>(), 3.0 * 100.0 / 19.0);
}
