// `toponav render` and `toponav gui` end to end on a generated building: frames per step, a
// decodable video of one frame per step, --step, --results --filter, gui --results under Xvfb
// (screenshot compared to the headless frame), and the no-display message. Plus live mode:
// an override produces a branch whose first own step is the chosen candidate.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <opencv2/videoio.hpp>
#include <sys/wait.h>

#include "app/live_session.h"
#include "app/results_session.h"
#include "app/trace_frames.h"
#include "engine/evaluation.h"
#include "engine/geodesic.h"
#include "engine/results_io.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/region_codes.h"
#include "sim/layout_generator.h"
#include "tests/ui/ui_fixture.h"

using namespace toponav;
namespace fs = std::filesystem;

namespace {

int run(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " + TOPONAV_BINARY + " " + args + " > /dev/null 2> " +
                          (test::test_output_dir() / "cli_stderr.txt").string();
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string stderr_text() {
  std::ifstream f(test::test_output_dir() / "cli_stderr.txt");
  return std::string(std::istreambuf_iterator<char>(f), {});
}

/// A generated building, three episodes on it and a results directory of the random agent
/// (short runs fail in several ways, so tags to filter exist), made once per test process.
struct World {
  fs::path root = test::test_output_dir() / "world";
  fs::path buildings = root / "buildings", results = root / "results";
  std::shared_ptr<const sim::Building> building;
  std::vector<engine::Episode> episodes;
  std::vector<engine::Outcome> outcomes;
  World() {
    fs::remove_all(root);
    // the first building of the test split that generates (the generator is being reworked; any
    // building with geometry serves)
    for (int k = 0; !building && k < 10; ++k) {
      try {
        building = std::make_shared<const sim::Building>(sim::generate_building("test", 21, k));
      } catch (const sim::Error&) {
      }
    }
    if (!building) throw std::runtime_error("no test building generates");
    sim::write_building(*building, buildings / building->id);
    const char goals[] = {'k', 'b', 'a', 'l', 'h', 'o'};
    for (int i = 0; episodes.size() < 4 && i < 200; ++i) {
      const char goal = goals[i % 6];
      const int start = (i * 7) % building->nav.size();
      const auto targets = engine::viewpoints_of_type(building->nav, goal);
      if (targets.empty() || building->nav.viewpoints[start].region_code == goal) continue;
      engine::Episode e;
      e.scan = building->id;
      e.path_id = "g" + std::to_string(i);
      e.instructions = {std::string("go to the ") + std::string(sim::region_code_name(goal))};
      e.goal_region_label = goal;
      for (int v : engine::shortest_path(building->nav, start, targets)) e.path.push_back(building->nav.viewpoints[v].id);
      episodes.push_back(e);
    }
    engine::save_episodes(episodes, root / "episodes.json");
    engine::EvalConfig ec;
    ec.buildings = buildings;
    ec.episodes = root / "episodes.json";
    ec.agent.spec = engine::AgentSpec::parse("random");
    ec.agent.max_steps = 5;
    ec.threads = 1;
    ec.out = results;
    engine::run_eval(ec);
    outcomes = engine::load_outcomes(results / "outcomes.json");
  }
  fs::path trace_of(int i) const { return results / "traces" / app::trace_file_name(outcomes[static_cast<size_t>(i)].instr_id); }
};

World& world() {
  static World w;
  return w;
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

int decoded_frames(const fs::path& video) {
  cv::VideoCapture cap(video.string());
  if (!cap.isOpened()) return -1;
  int n = 0;
  cv::Mat f;
  while (cap.read(f)) {
    EXPECT_EQ(f.cols, 1280);
    EXPECT_EQ(f.rows, 720);
    ++n;
  }
  return n;
}

}  // namespace

TEST(RenderCli, OnePngPerStepAndAVideoOfOneFramePerStep) {
  const World& w = world();
  const engine::Trace t = engine::load_trace(w.trace_of(0));
  const fs::path out = test::test_output_dir() / "frames", video = test::test_output_dir() / "episode.mp4";
  fs::remove_all(out);
  ASSERT_EQ(run("render --trace " + w.trace_of(0).string() + " --out " + out.string() + " --video " + video.string()), 0)
      << stderr_text();
  EXPECT_EQ(files_in(out).size(), t.steps.size());  // the folder holds only the frames
  EXPECT_EQ(decoded_frames(video), static_cast<int>(t.steps.size()));
  const cv::Mat f0 = cv::imread((out / "frame_0000.png").string());
  EXPECT_EQ(f0.cols, 1280);
  EXPECT_EQ(f0.rows, 720);
  // --step K renders exactly that frame, the same pixels as the full run
  const fs::path one = test::test_output_dir() / "one";
  fs::remove_all(one);
  const int k = static_cast<int>(t.steps.size()) - 1;
  ASSERT_EQ(run("render --trace " + w.trace_of(0).string() + " --step " + std::to_string(k) + " --out " + one.string()), 0);
  const auto files = files_in(one);
  ASSERT_EQ(files.size(), 1u);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.png", k);
  EXPECT_EQ(files[0].filename(), name);
  EXPECT_EQ(test::image_diff(cv::imread(files[0].string()), cv::imread((out / name).string())).second, 0);
  // a step past the end is a one-line error and writes nothing
  EXPECT_NE(run("render --trace " + w.trace_of(0).string() + " --step 99 --out " + (one / "x").string()), 0);
  EXPECT_FALSE(fs::exists(one / "x"));
}

TEST(RenderCli, ResultsFilterRendersOneVideoPerTaggedEpisode) {
  const World& w = world();
  std::map<std::string, int> counts;
  for (const auto& o : w.outcomes)
    for (const auto& tag : o.tags) ++counts[tag];
  ASSERT_FALSE(counts.empty()) << "the random agent's runs carry no tags";
  const std::string tag = counts.begin()->first;
  const fs::path out = test::test_output_dir() / "videos";
  fs::remove_all(out);
  ASSERT_EQ(run("render --results " + w.results.string() + " --filter " + tag + " --out " + out.string()), 0) << stderr_text();
  const auto files = files_in(out);
  EXPECT_EQ(static_cast<int>(files.size()), counts[tag]);
  for (const auto& o : w.outcomes) {
    const bool tagged = std::find(o.tags.begin(), o.tags.end(), tag) != o.tags.end();
    const fs::path v = out / (o.instr_id + ".mp4");
    EXPECT_EQ(fs::exists(v), tagged) << o.instr_id;
    if (tagged) EXPECT_EQ(decoded_frames(v), static_cast<int>(engine::load_trace(w.results / "traces" / app::trace_file_name(o.instr_id)).steps.size()));
  }
  EXPECT_NE(run("render --results " + w.results.string() + " --filter no_such_tag --out " + out.string()), 0);
  EXPECT_NE(stderr_text().find("unknown --filter tag"), std::string::npos);
}

TEST(GuiCli, WithoutADisplaySaysSoAndPointsToRender) {
  EXPECT_EQ(run("gui --trace " + world().trace_of(0).string(), "env -u DISPLAY -u WAYLAND_DISPLAY"), 1);
  const std::string err = stderr_text();
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("render"), std::string::npos) << err;
}

TEST(GuiCli, ResultsWindowUnderXvfbMatchesTheHeadlessFrame) {
  if (std::system("command -v Xvfb > /dev/null") != 0) GTEST_FAIL() << "Xvfb not installed (scripts/install-deps.sh installs it)";
  const World& w = world();
  // a display of our own, numbered by pid so parallel test processes don't collide
  const std::string display = ":" + std::to_string(100 + getpid() % 400);
  const pid_t xvfb = fork();
  if (xvfb == 0) {
    execlp("Xvfb", "Xvfb", display.c_str(), "-screen", "0", "1280x720x24", "+extension", "GLX", "-nolisten", "tcp", nullptr);
    _exit(127);
  }
  const fs::path shot = test::test_output_dir() / "gui_results.png";
  fs::remove(shot);
  int rc = -1;
  for (int attempt = 0; attempt < 20 && rc != 0; ++attempt) {  // until Xvfb accepts clients
    usleep(250 * 1000);
    rc = run("gui --results " + w.results.string() + " --screenshot " + shot.string() + " --frames 3", "DISPLAY=" + display);
  }
  kill(xvfb, SIGTERM);
  waitpid(xvfb, nullptr, 0);
  ASSERT_EQ(rc, 0) << stderr_text();
  const cv::Mat window = cv::imread(shot.string());
  ASSERT_EQ(window.cols, 1280);
  ASSERT_EQ(window.rows, 720);
  // the same state headlessly: the browser sidebar and the first episode at step 1
  app::ResultsSession s(w.results);
  s.open(0);
  app::HeadlessRenderer r;
  app::TraceFrames frames(r, s.trace(), s.building(), s.outcome());
  const ui::EpisodeView v = frames.view(0);
  ui::UiState ui;
  ui::FrameInput in;
  in.views[0] = &v;
  in.list = &s.list();
  const cv::Mat headless = r.render(in, ui);
  const auto [mean, max] = test::image_diff(window, headless);
  if (mean > 1.0) cv::imwrite((test::test_output_dir() / "gui_results_headless.png").string(), headless);
  EXPECT_LE(mean, 1.0) << "max " << max;
}

TEST(LiveSession, OverrideProducesABranchWhoseFirstStepIsTheChosenCandidate) {
  const World& w = world();
  engine::AgentConfig cfg;
  cfg.spec = engine::AgentSpec::parse("G*,P*,M");
  sim::SimulatorConfig sc;
  sc.render = false;
  engine::Agent agent(sim::Simulator(w.building, sc), w.episodes.front(), 0, cfg,
                      engine::AgentModules::resolve(cfg.spec, nullptr));
  engine::Trace header;
  header.building = w.building->id;
  header.episode = w.episodes.front();
  app::LiveSession live(agent, header);
  ASSERT_TRUE(live.step(0));
  ASSERT_TRUE(live.step(0));
  const engine::StepRecord& own = live.branch(0).trace.steps[1];
  ASSERT_GE(own.candidates.size(), 1u);
  // a candidate other than the agent's own choice
  const int pick = own.chosen == 0 && own.candidates.size() > 1 ? 1 : 0;
  const std::string forced = own.candidates[static_cast<size_t>(pick)].viewpoint;
  const int b = live.override_step(0, 1, forced);
  ASSERT_EQ(live.size(), 2);
  const app::Branch& br = live.branch(b);
  EXPECT_EQ(br.parent, 0);
  EXPECT_EQ(br.fork_step, 1);
  ASSERT_GE(br.trace.steps.size(), 2u);
  EXPECT_EQ(br.trace.steps[0].viewpoint, live.branch(0).trace.steps[0].viewpoint);  // shared prefix
  EXPECT_TRUE(br.trace.steps[1].forced);
  EXPECT_EQ(br.trace.steps[1].chosen_viewpoint(), forced);
  if (br.trace.steps.size() > 2) EXPECT_EQ(br.trace.steps[2].viewpoint, forced);
  EXPECT_TRUE(br.agent.done());  // continued to the end
  // the original branch is untouched
  EXPECT_EQ(live.branch(0).trace.steps.size(), 2u);
  EXPECT_THROW(live.override_step(0, 1, "no-such-viewpoint"), sim::Error);
  EXPECT_EQ(live.size(), 2);
  // both continuations side by side, headlessly (written for a person to look at)
  app::HeadlessRenderer r;
  app::TraceFrames fa(r, live.branch(0).trace, w.building), fb(r, br.trace, w.building);
  const ui::EpisodeView va = fa.view(1), vb = fb.view(1);
  ui::UiState ui;
  ui.step = 1;
  ui::FrameInput in;
  in.views[0] = &va;
  in.views[1] = &vb;
  in.view_count = 2;
  const cv::Mat img = r.render(in, ui);
  cv::imwrite((test::test_output_dir() / "live_side_by_side.png").string(), img);
  cv::Scalar mean, sd;
  cv::meanStdDev(img, mean, sd);
  EXPECT_GT(sd[0], 10.0);  // not a blank frame
}

// Figures for docs/benchmarks.md (not part of the suite):
//   build/tests/toponav_tests --gtest_also_run_disabled_tests --gtest_filter='UiBench.*'
TEST(UiBench, DISABLED_HeadlessFramesPerSecond) {
  using Clock = std::chrono::steady_clock;
  const World& w = world();
  std::vector<engine::Trace> traces;
  for (size_t i = 0; i < w.outcomes.size(); ++i) traces.push_back(engine::load_trace(w.trace_of(static_cast<int>(i))));
  app::HeadlessRenderer r;
  auto secs = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  {
    app::TraceFrames f(r, traces[0], w.building);
    f.frame(0);
    const int n = 200;
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) f.frame(0);
    std::printf("panels only (same step, no panorama render): %.1f frames/s\n", n / secs(t0));
  }
  int frames = 0;
  double video_s = 0;
  for (int rep = 0; rep < 5; ++rep)
    for (const auto& t : traces) {
      app::TraceFrames f(r, t, w.building);
      cv::VideoWriter v((test::test_output_dir() / "bench.mp4").string(), cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 2.0,
                        cv::Size(1280, 720));
      const auto t0 = Clock::now();
      for (int k = 0; k < f.steps(); ++k, ++frames) v.write(f.frame(k));
      v.release();
      video_s += secs(t0);
    }
  std::printf("video end to end (panorama render + panels + readback + H.264, no PNG): %.1f frames/s over %d frames\n",
              frames / video_s, frames);
}
