// `toponav export` (a step's scene graph as JSON and DOT), `toponav map --trace` and eval's CSV
// files, end to end through the executable on a generated building.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>

#include "engine/results_io.h"
#include "engine/trace.h"
#include "tests/app/cli_run.h"

namespace fs = std::filesystem;
using json = nlohmann::json;
using toponav::test::CliRun;

namespace {

CliRun run(const std::string& args) { return toponav::test::run_toponav("export_cli", args); }

std::string text_of(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// One generated building, a few episodes, and a G,P*,M run (the shipped CGGN imagines rooms).
struct World {
  // per process: ctest runs this file's tests as parallel processes
  fs::path root = fs::path(TOPONAV_TEST_OUTPUT) / "export_cli" / ("world_" + std::to_string(::getpid()));
  fs::path buildings = root / "buildings", results = root / "results";
  fs::path trace;  // the longest trace
  World() {
    fs::remove_all(root);
    fs::create_directories(root);
    EXPECT_EQ(run("gen --split test --count 1 --seed 5 --quiet --out " + buildings.string()).code, 0);
    EXPECT_EQ(run("episodes --buildings " + buildings.string() + " --count 4 --seed 0 --out " + (root / "e.json").string()).code, 0);
    const CliRun r = run("eval --buildings " + buildings.string() + " --episodes " + (root / "e.json").string() +
                         " --agent G,P*,M --quiet --out " + results.string());
    EXPECT_EQ(r.code, 0) << r.err;
    size_t best = 0;
    for (const auto& e : fs::directory_iterator(results / "traces")) {
      const size_t steps = toponav::engine::load_trace(e.path()).steps.size();
      if (steps > best) best = steps, trace = e.path();
    }
  }
};

const World& world() {
  static const World w;
  return w;
}

}  // namespace

TEST(ExportCli, JsonHoldsTheStepsGraphImaginedRoomsAndTrueRegions) {
  const World& w = world();
  ASSERT_FALSE(w.trace.empty());
  const toponav::engine::Trace t = toponav::engine::load_trace(w.trace);
  const int k = static_cast<int>(t.steps.size()) - 1;
  const fs::path out = w.root / "step.json";
  const CliRun r = run("export --trace " + w.trace.string() + " --step " + std::to_string(k) + " --format json --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(text_of(out));
  const auto& rec = t.steps[static_cast<size_t>(k)];
  EXPECT_EQ(j.at("step"), k);
  EXPECT_EQ(j.at("viewpoint"), rec.viewpoint);
  EXPECT_EQ(j.at("rooms").size(), rec.graph.rooms.size());
  EXPECT_EQ(j.at("cameras").size(), rec.graph.cameras.size());
  EXPECT_EQ(j.at("room_edges").size(), rec.graph.room_edges.size());
  EXPECT_EQ(j.at("current_room"), rec.room);
  ASSERT_EQ(j.at("imagined").size(), rec.prediction.nodes.size());
  EXPECT_GT(rec.prediction.nodes.size(), 0u) << "G should imagine rooms at the last step";
  // every camera's true region is the region of the step that added it
  for (const json& c : j.at("cameras")) {
    const int step = c.at("step");
    EXPECT_EQ(c.at("true_region"), t.steps[static_cast<size_t>(step)].truth.region);
  }
  // a room's class distribution sums to about one (entries under 0.001 are left out)
  for (const json& room : j.at("rooms")) {
    double s = 0;
    for (const auto& [code, p] : room.at("probs").items()) s += p.get<double>();
    EXPECT_NEAR(s, 1.0, 0.03);
  }
  // standard output when no --out is given: same text
  const fs::path via_stdout = w.root / "stdout.json";
  ASSERT_EQ(std::system((std::string(TOPONAV_BINARY) + " export --trace " + w.trace.string() + " --step " + std::to_string(k) +
                         " > " + via_stdout.string()).c_str()), 0);
  EXPECT_EQ(text_of(via_stdout), text_of(out));
}

TEST(ExportCli, DotHasANodePerRoomCameraAndImaginedRoomAndGraphvizRendersIt) {
  const World& w = world();
  ASSERT_FALSE(w.trace.empty());
  const toponav::engine::Trace t = toponav::engine::load_trace(w.trace);
  const int k = static_cast<int>(t.steps.size()) - 1;
  const fs::path out = w.root / "step.dot";
  ASSERT_EQ(run("export --trace " + w.trace.string() + " --step " + std::to_string(k) + " --format dot --out " + out.string()).code, 0);
  const std::string dot = text_of(out);
  const auto& rec = t.steps[static_cast<size_t>(k)];
  // read the node declarations back
  std::set<std::string> rooms, cameras, imagined;
  const std::regex decl(R"(^  ([rci])(\d+) \[)");
  std::stringstream lines(dot);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, decl)) continue;
    (m[1] == "r" ? rooms : m[1] == "c" ? cameras : imagined).insert(m[2]);
  }
  EXPECT_EQ(rooms.size(), rec.graph.rooms.size());
  EXPECT_EQ(cameras.size(), rec.graph.cameras.size());
  EXPECT_EQ(imagined.size(), rec.prediction.nodes.size());
  EXPECT_EQ(dot.rfind("graph scene {", 0), 0u);
  if (std::system("command -v dot > /dev/null") != 0) GTEST_SKIP() << "Graphviz not installed (scripts/install-deps.sh installs it)";
  const fs::path png = w.root / "step.png";
  ASSERT_EQ(std::system(("dot -Tpng " + out.string() + " -o " + png.string() + " 2> /dev/null").c_str()), 0);
  const cv::Mat img = cv::imread(png.string());
  ASSERT_FALSE(img.empty());
  EXPECT_GT(img.cols * img.rows, 100 * 100);
}

TEST(ExportCli, BadStepOrTraceIsAOneLineErrorAndWritesNothing) {
  const World& w = world();
  ASSERT_FALSE(w.trace.empty());
  const fs::path out = w.root / "never.json";
  CliRun r = run("export --trace " + w.trace.string() + " --step 999 --out " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(w.trace.string() + ": --step 999: the trace has steps 0 to"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // a trace whose room edge names a room that does not exist (was a use-after-free in the panel)
  std::string text = text_of(w.trace);
  const size_t at = text.find("\"room_edges\":[");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 14, text[at + 14] == ']' ? "[-3,0]" : "[-3,0],");
  const fs::path bad = w.root / "bad_trace.json";
  std::ofstream(bad) << text;
  r = run("export --trace " + bad.string() + " --step 0 --out " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad_trace.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("room edge (-3, 0) names an unknown node"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(run("export --trace " + w.trace.string() + " --step 0 --format svg").code, 0);
}

TEST(MapCli, TraceMapDrawsThePathAndALegendOnEveryFloor) {
  const World& w = world();
  ASSERT_FALSE(w.trace.empty());
  const toponav::engine::Trace t = toponav::engine::load_trace(w.trace);
  const fs::path building = w.buildings / t.building;
  ASSERT_EQ(run("map " + building.string() + " --out " + (w.root / "plain.png").string()).code, 0);
  const CliRun r = run("map " + building.string() + " --trace " + w.trace.string() + " --out " + (w.root / "path.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat plain = cv::imread((w.root / "plain.png").string()), path = cv::imread((w.root / "path.png").string());
  ASSERT_FALSE(plain.empty());
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.cols, plain.cols);
  EXPECT_EQ(path.rows, plain.rows + 28);  // the legend line
  // the agent's path is drawn in its red (BGR 40, 40, 230) where the plain map has none
  int red_plain = 0, red_path = 0;
  for (int y = 0; y < plain.rows; ++y)
    for (int x = 0; x < plain.cols; ++x) {
      auto is_red = [](const cv::Vec3b& p) { return p[2] > 200 && p[1] < 70 && p[0] < 70; };
      red_plain += is_red(plain.at<cv::Vec3b>(y, x));
      red_path += is_red(path.at<cv::Vec3b>(y, x));
    }
  ASSERT_GT(t.trajectory.size(), 1u);
  EXPECT_GT(red_path, red_plain + 50);
  // a trace of another building is refused
  const fs::path other = w.root / "other_building";
  ASSERT_EQ(run("gen --split val --count 1 --seed 3 --quiet --out " + other.string()).code, 0);
  fs::path b2;
  for (const auto& e : fs::directory_iterator(other)) b2 = e.path();
  const CliRun bad = run("map " + b2.string() + " --trace " + w.trace.string() + " --out " + (w.root / "never.png").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("a trace of building " + t.building), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(w.root / "never.png"));
}

TEST(EvalCli, WritesOutcomesAndMetricsCsvBesideTheJson) {
  const World& w = world();
  const std::string csv = text_of(w.results / "outcomes.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.rfind("instr_id,success,oracle_success,stopped,", 0), 0u);
  const json outcomes = json::parse(text_of(w.results / "outcomes.json"));
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), outcomes.size() + 1);
  const std::string metrics = text_of(w.results / "metrics.csv");
  EXPECT_NE(metrics.find("\nsr,"), std::string::npos);
  EXPECT_NE(metrics.find("\nslots.agent,\"G,P*,M\"\n"), std::string::npos) << metrics;
}

TEST(CliHabits, EvalReportsProgressInPlainLinesWhenStderrIsAFileAndLeavesOutWrongRoomForRoomGoals) {
  const World& w = world();
  const fs::path err = w.root / "eval_progress.stderr", out = w.root / "eval_progress.stdout";
  const std::string cmd = std::string(TOPONAV_BINARY) + " eval --buildings " + w.buildings.string() + " --episodes " +
                          (w.root / "e.json").string() + " --agent random --out " + (w.root / "r2").string() + " > " +
                          out.string() + " 2> " + err.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string e = text_of(err), o = text_of(out);
  EXPECT_EQ(e.find('\r'), std::string::npos) << "no bar redrawn in place in a log file";
  EXPECT_TRUE(std::regex_search(e, std::regex(R"(eval: (\d+)/\1 entries \(100 %\), \d+ s\n)"))) << e;
  EXPECT_NE(o.find("SR "), std::string::npos) << o;
  EXPECT_EQ(o.find("wrong-room "), std::string::npos) << "100 % by construction for room goals: " << o;
  EXPECT_NE(o.find("wrong-room-stop"), std::string::npos) << o;
}

TEST(CliHabits, HelpShowsDefaultsAndInfoListsViewpoints) {
  const World& w = world();
  const fs::path help = w.root / "help.txt";
  ASSERT_EQ(std::system((std::string(TOPONAV_BINARY) + " eval --help > " + help.string()).c_str()), 0);
  const std::string h = text_of(help);
  for (const char* s : {"--agent TEXT=G,P,M", "--max-steps INT:INT in [1 - 100000]=15", "--top-k INT:INT in [1 - 1000]=3", "--seed UINT:SEED=0", "P~",
                        "--out TEXT REQUIRED"})
    EXPECT_NE(h.find(s), std::string::npos) << s << "\n" << h;
  ASSERT_EQ(std::system((std::string(TOPONAV_BINARY) + " pano --help > " + help.string()).c_str()), 0);
  EXPECT_NE(text_of(help).find("--size TEXT=512x256"), std::string::npos) << text_of(help);
  EXPECT_NE(text_of(help).find("--heading FLOAT=0"), std::string::npos) << text_of(help);
  fs::path building;
  for (const auto& e : fs::directory_iterator(w.buildings)) building = e.path();
  const fs::path list = w.root / "info.txt";
  ASSERT_EQ(std::system((std::string(TOPONAV_BINARY) + " info " + building.string() + " --viewpoints > " + list.string()).c_str()), 0);
  // every listed id renders a panorama: the list is what pano --viewpoint takes
  std::smatch m;
  const std::string text = text_of(list);
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(\n([0-9a-f]{32}) +\d+ )"))) << text;
  EXPECT_EQ(run("pano " + building.string() + " --viewpoint " + m[1].str() + " --size 64x32 --out " + (w.root / "p.png").string()).code, 0);
}

TEST(PlotCli, WritesEveryChartForTwoRunsNonBlankAndRefusesAThirdRun) {
  const World& w = world();
  const fs::path base = w.root / "plot_base";
  ASSERT_EQ(run("eval --buildings " + w.buildings.string() + " --episodes " + (w.root / "e.json").string() +
                " --agent baseline --quiet --out " + base.string()).code, 0);
  const fs::path out = w.root / "plots";
  const CliRun r = run("plot --results " + base.string() + " --results " + w.results.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"sr_by_goal.png", "spl_by_goal.png", "sr_by_length.png", "spl_by_length.png", "sr_by_floors.png",
                        "spl_by_floors.png", "tags.png"}) {
    const cv::Mat img = cv::imread((out / f).string());
    ASSERT_FALSE(img.empty()) << f;
    cv::Scalar mean, sd;
    cv::meanStdDev(img, mean, sd);
    EXPECT_GT(sd[0], 20.0) << f << " looks blank";
    // both runs' colours (blue and orange bars) appear: a chart of two runs
    int blue = 0, orange = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        blue += p == cv::Vec3b(180, 119, 31);
        orange += p == cv::Vec3b(14, 127, 255);
      }
    EXPECT_GT(blue, 50) << f;
    EXPECT_GT(orange, 50) << f;
  }
  // its own charts are replaced; a third run is an error, and nothing is written
  ASSERT_EQ(run("plot --results " + base.string() + " --out " + out.string()).code, 0);
  const CliRun three = run("plot --results " + base.string() + " --results " + base.string() + " --results " +
                           base.string() + " --out " + (w.root / "never").string());
  EXPECT_EQ(three.code, 1);
  EXPECT_NE(three.err.find("once or twice"), std::string::npos) << three.err;
  EXPECT_FALSE(fs::exists(w.root / "never"));
}

namespace {

/// Runs toponav with `args` (stderr to `err`), sends SIGINT after `after_ms`, and returns the exit
/// status (-1 when it did not exit by itself within 60 s).
int run_and_interrupt(const std::string& args, const fs::path& err, int after_ms) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = "exec " + std::string(TOPONAV_BINARY) + " " + args + " > /dev/null 2> " + err.string();
    execl("/bin/sh", "sh", "-c", cmd.c_str(), nullptr);
    _exit(127);
  }
  usleep(static_cast<useconds_t>(after_ms) * 1000);
  kill(pid, SIGINT);
  int status = 0;
  for (int i = 0; i < 600; ++i) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
    usleep(100000);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}


}  // namespace

TEST(Interrupt, SigintDuringEvalKeepsTheFinishedEntriesAndResumeRunsTheRest) {
  const World& w = world();
  const fs::path dir = w.root / "interrupt";
  fs::create_directories(dir);
  // enough work to be interrupted in the middle: the learned agent renders every panorama
  ASSERT_EQ(run("episodes --buildings " + w.buildings.string() + " --count 150 --seed 1 --out " + (dir / "e.json").string()).code, 0);
  const fs::path err = dir / "eval.stderr";
  const std::string eval = "eval --buildings " + w.buildings.string() + " --episodes " + (dir / "e.json").string() +
                           " --agent G,P,M --threads 1 --out " + (dir / "res").string();
  const int code = run_and_interrupt(eval, err, 1500);
  const std::string e = text_of(err);
  if (code == 0) GTEST_SKIP() << "the run finished before the signal: nothing to check on this machine";
  EXPECT_EQ(code, 130) << e;
  EXPECT_NE(e.find("interrupted (SIGINT or SIGTERM): "), std::string::npos) << e;
  EXPECT_EQ(toponav::test::leftovers(dir), 0);
  EXPECT_FALSE(fs::exists(dir / "res" / "results.json"));  // never a finished run's files
  if (e.find("nothing written") != std::string::npos) {
    EXPECT_FALSE(fs::exists(dir / "res"));
  } else {
    EXPECT_NE(e.find("entries finished and kept"), std::string::npos) << e;
    EXPECT_TRUE(fs::exists(dir / "res" / "partial" / "results.json"));
    fs::copy(dir / "res", dir / "res_copy", fs::copy_options::recursive);  // (a run against itself is refused first)
    EXPECT_NE(run("diff " + (dir / "res").string() + " " + (dir / "res_copy").string()).err.find("--resume"), std::string::npos);
    const auto resumed = run(eval + " --resume --quiet");
    EXPECT_EQ(resumed.code, 0) << resumed.err;
    size_t entries = 0;  // one per instruction of each episode
    for (const auto& ep : nlohmann::json::parse(text_of(dir / "e.json"))) entries += ep.at("instructions").size();
    EXPECT_EQ(toponav::engine::load_results(dir / "res" / "results.json").size(), entries);
    EXPECT_FALSE(fs::exists(dir / "res" / "partial"));
    // render's interrupt names the output the user gave, not its hidden staging folder (it did)
    const fs::path render_err = dir / "render.stderr";
    const int rc = run_and_interrupt("render --results " + (dir / "res").string() + " --out " + (dir / "videos").string(),
                                     render_err, 1000);
    const std::string r = text_of(render_err);
    EXPECT_EQ(toponav::test::leftovers(dir), 0);
    if (rc != 130) GTEST_SKIP() << "render finished before the signal: its interrupt message was not seen on this machine";
    EXPECT_NE(r.find((dir / "videos").string()), std::string::npos) << r;
    EXPECT_EQ(r.find(".tmp"), std::string::npos) << r;
  }
}
