// train predictor / eval-predictor / eval --predictor: the files they write, their one-line
// refusals, and the shipped weights' margin over the type-Markov chain on held-out buildings.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/app/cli_run.h"

namespace fs = std::filesystem;

namespace {

using toponav::test::CliRun;

CliRun run(const std::string& args) { return toponav::test::run_toponav("predictor_cli", args); }

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "predictor_cli" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// Graph-only buildings are enough for the predictor: generated ones (meshes are not read).
fs::path buildings(const fs::path& dir, const std::string& split, int count, int seed) {
  const fs::path b = dir / ("buildings_" + split);
  EXPECT_EQ(run("gen --split " + split + " --count " + std::to_string(count) + " --seed " + std::to_string(seed) +
                " --quiet --out " + b.string()).code, 0);
  return b;
}

nlohmann::json read_json(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(PredictorCli, TrainsAndEvaluatesBothModelsOnTheSameSamples) {
  const fs::path dir = scratch("train_eval");
  const fs::path train = buildings(dir, "train", 3, 1), val = buildings(dir, "val", 1, 1);
  const fs::path w = dir / "p.tnw";
  const CliRun t = run("train predictor --buildings " + train.string() + " --val " + val.string() + " --out " + w.string() +
                       " --iterations 20 --hidden 8 --layers 1 --mixtures 2 --seed 3 --quiet");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(fs::is_regular_file(w));
  EXPECT_GT(fs::file_size(dir / "p_loss.png"), 1000u);

  const CliRun e = run("eval-predictor --buildings " + val.string() + " --weights " + w.string() + " --samples 40 --out " +
                       (dir / "e.json").string());
  ASSERT_EQ(e.code, 0) << e.err;
  const auto j = read_json(dir / "e.json");
  EXPECT_EQ(j.at("samples"), 40);
  EXPECT_EQ(j.at("nodes"), 5);
  for (const char* model : {"cggn", "type_markov", "baseline"})
    for (const char* key : {"node_top1", "node_top5", "edge_accuracy", "edge_recall"}) {
      const double v = j.at(model).at(key).get<double>();
      EXPECT_TRUE(v >= 0.0 && v <= 100.0) << model << "." << key << " = " << v;
    }
  EXPECT_EQ(j.at("type_markov"), j.at("baseline"));
  EXPECT_GE(j.at("cggn").at("node_top5").get<double>(), j.at("cggn").at("node_top1").get<double>());

  // --nodes other than the weights' B: refused in one line naming the file, nothing written
  const CliRun n = run("eval-predictor --buildings " + val.string() + " --weights " + w.string() + " --nodes 3 --out " +
                       (dir / "n.json").string());
  EXPECT_NE(n.code, 0);
  EXPECT_EQ(lines(n.err), 1) << n.err;
  EXPECT_NE(n.err.find("p.tnw"), std::string::npos) << n.err;
  EXPECT_FALSE(fs::exists(dir / "n.json"));
}

TEST(PredictorCli, CorruptOrWrongWeightsAreOneLineErrors) {
  const fs::path dir = scratch("corrupt");
  const fs::path val = buildings(dir, "val", 1, 2);
  std::ofstream(dir / "bad.tnw") << "TOPONAVW not really";
  for (const std::string& cmd :
       {"eval-predictor --buildings " + val.string() + " --weights " + (dir / "bad.tnw").string() + " --out " + (dir / "e.json").string(),
        "eval-predictor --buildings " + val.string() + " --weights " + (dir / "missing.tnw").string() + " --out " + (dir / "e.json").string()}) {
    const CliRun r = run(cmd);
    EXPECT_NE(r.code, 0) << cmd;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(".tnw"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "e.json"));
  // eval --predictor: the same file, the same kind of line, no results folder
  ASSERT_EQ(run("episodes --buildings " + val.string() + " --count 2 --seed 0 --out " + (dir / "ep.json").string()).code, 0);
  const CliRun r = run("eval --buildings " + val.string() + " --episodes " + (dir / "ep.json").string() +
                       " --agent G,P*,M --predictor " + (dir / "bad.tnw").string() + " --quiet --out " + (dir / "res").string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.tnw"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "res"));
  // a training set without a single room edge
  const CliRun t = run("train predictor --buildings " + (dir / "nothing").string() + " --out " + (dir / "x.tnw").string());
  EXPECT_NE(t.code, 0);
  EXPECT_EQ(lines(t.err), 1) << t.err;
}

TEST(PredictorCli, EvalNamesTheLearnedPredictorAndScoresTheImagination) {
  const fs::path dir = scratch("in_loop");
  const fs::path b = buildings(dir, "test", 1, 5);
  ASSERT_EQ(run("episodes --buildings " + b.string() + " --count 3 --seed 0 --out " + (dir / "ep.json").string()).code, 0);
  for (const std::string& predictor : {std::string(""), std::string(" --predictor markov")}) {
    const fs::path out = dir / (predictor.empty() ? "cggn" : "markov");
    const CliRun r = run("eval --buildings " + b.string() + " --episodes " + (dir / "ep.json").string() +
                         " --agent G,P*,M --quiet" + predictor + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto m = read_json(out / "metrics.json");
    const std::string slot = m.at("slots").at("prediction").get<std::string>();
    EXPECT_NE(slot.find(predictor.empty() ? "cggn" : "type-markov"), std::string::npos) << slot;
    ASSERT_TRUE(m.contains("prediction_next_room_accuracy"));
    const auto& per = m.at("prediction_next_room_accuracy_per_episode");
    EXPECT_EQ(per.size(), m.at("episodes").get<size_t>());
    for (const auto& [id, v] : per.items())
      if (!v.is_null()) EXPECT_TRUE(v.get<double>() >= 0.0 && v.get<double>() <= 100.0);
    // every trace carries its episode's value
    for (const auto& e : fs::directory_iterator(out / "traces")) {
      const auto t = read_json(e.path());
      ASSERT_TRUE(t.contains("prediction_next_room_accuracy"));
      EXPECT_EQ(t.at("prediction_next_room_accuracy"), per.at(t.at("instr_id").get<std::string>()));
    }
  }
}

TEST(PredictorCli, ATypeMarkovTableFileIsTheStandInWithThatTable) {
  const fs::path dir = scratch("markov_file");
  const fs::path b = buildings(dir, "test", 1, 5);
  ASSERT_EQ(run("episodes --buildings " + b.string() + " --count 3 --seed 0 --out " + (dir / "ep.json").string()).code, 0);
  // the shipped table by name and the same table as a file: the same run, the file named in the slot
  fs::copy_file(fs::path(TOPONAV_SOURCE_DIR) / "resources" / "type_markov.json", dir / "table.json");
  const std::string eval = "eval --buildings " + b.string() + " --episodes " + (dir / "ep.json").string() +
                           " --agent G,P*,M --quiet --out ";
  ASSERT_EQ(run(eval + (dir / "by_name").string() + " --predictor markov").code, 0);
  const CliRun r = run(eval + (dir / "by_file").string() + " --predictor " + (dir / "table.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  auto bytes = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes(dir / "by_name" / "results.json"), bytes(dir / "by_file" / "results.json"));
  EXPECT_EQ(bytes(dir / "by_name" / "outcomes.json"), bytes(dir / "by_file" / "outcomes.json"));
  const std::string slot = read_json(dir / "by_file" / "metrics.json").at("slots").at("prediction");
  EXPECT_NE(slot.find("type-markov"), std::string::npos) << slot;
  EXPECT_NE(slot.find("table.json"), std::string::npos) << slot;
  // a file that is not a table: one line naming it, nothing written
  std::ofstream(dir / "not_a_table.json") << "{\"counts\": 3}";
  const CliRun bad = run(eval + (dir / "bad").string() + " --predictor " + (dir / "not_a_table.json").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("not_a_table.json"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

TEST(PredictorCli, ShippedWeightsBeatTheTypeMarkovChainOnHeldOutBuildings) {
  // the shipped predictor was trained on the default train split (seed 0); these are test-split
  // buildings of another seed
  const fs::path dir = scratch("shipped");
  const fs::path b = buildings(dir, "test", 6, 7);
  const CliRun e = run("eval-predictor --buildings " + b.string() + " --samples 600 --out " + (dir / "e.json").string());
  ASSERT_EQ(e.code, 0) << e.err;
  const auto j = read_json(dir / "e.json");
  const double cggn = j.at("cggn").at("node_top1"), markov = j.at("type_markov").at("node_top1");
  EXPECT_GE(cggn, markov + 12.0) << "cggn " << cggn << " vs type-markov " << markov;
  EXPECT_GE(j.at("cggn").at("node_top5").get<double>(), j.at("type_markov").at("node_top5").get<double>());
}
