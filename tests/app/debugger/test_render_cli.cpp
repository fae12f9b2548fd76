// `toponav render` and `toponav gui` end to end on a generated building: frames per step, a
// decodable video of one frame per step, --step, --results --filter, gui --results under Xvfb
// (screenshot compared to the headless frame), and the no-display message. Plus live mode:
// an override produces a branch whose first own step is the chosen candidate.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <opencv2/videoio.hpp>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "app/debugger/live_session.h"
#include "app/resources.h"
#include "app/debugger/results_session.h"
#include "app/debugger/trace_frames.h"
#include "core/output_path.h"
#include "engine/evaluation.h"
#include "engine/geodesic.h"
#include "engine/outcome_diff.h"
#include "engine/results_io.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/region_codes.h"
#include "sim/procgen/generator.h"
#include "ui/episode_browser_panel.h"
#include "tests/ui/ui_fixture.h"
#include "tests/sim/furniture_fixture.h"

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
  fs::path results_b = root / "results_b";  //!< G*,P*,M (oracle perception and subgoals) with 15 steps: outcomes flip against the random agent's
  std::shared_ptr<const sim::Building> building;
  std::vector<engine::Episode> episodes;
  std::vector<engine::Outcome> outcomes;
  World() {
    fs::remove_all(root);
    // the first building of the test split that generates (the generator is being reworked; any
    // building with geometry serves)
    for (int k = 0; !building && k < 10; ++k) {
      try {
        building = std::make_shared<const sim::Building>(sim::generate_building("test", 21, k, toponav::test::fixture_furniture()));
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
    ec.textures = toponav::test::fixture_furniture().textures();
    ec.episodes = root / "episodes.json";
    ec.agent.spec = engine::AgentSpec::parse("random");
    ec.agent.max_steps = 5;
    ec.threads = 1;
    ec.out = results;
    engine::run_eval(ec);
    outcomes = engine::load_outcomes(results / "outcomes.json");
    ec.agent.spec = engine::AgentSpec::parse("G*,P*,M");
    ec.agent.max_steps = 15;
    ec.predictor = engine::make_type_markov_predictor(engine::load_type_markov(app::resources_dir() / "type_markov.json"));
    ec.out = results_b;
    engine::run_eval(ec);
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

/// Runs `gui ARGS --screenshot shot --frames 3` on a private Xvfb display; the exit code.
int gui_screenshot(const std::string& args, const fs::path& shot) {
  if (std::system("command -v Xvfb > /dev/null") != 0) {
    ADD_FAILURE() << "Xvfb not installed (scripts/install-deps.sh installs it)";
    return -1;
  }
  // a display of our own, numbered by pid so parallel test processes don't collide
  const std::string display = ":" + std::to_string(100 + getpid() % 400);
  const pid_t xvfb = fork();
  if (xvfb == 0) {
    execlp("Xvfb", "Xvfb", display.c_str(), "-screen", "0", "1280x720x24", "+extension", "GLX", "-nolisten", "tcp", nullptr);
    _exit(127);
  }
  fs::remove(shot);
  int rc = -1;
  for (int attempt = 0; attempt < 20 && rc != 0; ++attempt) {  // until Xvfb accepts clients
    usleep(250 * 1000);
    rc = run("gui " + args + " --screenshot " + shot.string() + " --frames 3", "DISPLAY=" + display);
  }
  kill(xvfb, SIGTERM);
  waitpid(xvfb, nullptr, 0);
  return rc;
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
  // the comment by which a later run knows the video is toponav's to replace, whatever the muxer's 'ftyp'
  {
    std::ifstream v(video, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(v)), {});
    EXPECT_NE(bytes.find(toponav::kVideoComment), std::string::npos);
  }
  EXPECT_EQ(toponav::not_written_by_toponav(video, toponav::OutputKind::kMp4), "");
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

// A write that fails under the staging folder (a full disk; here the file-size limit, with
// SIGXFSZ ignored so the write returns EFBIG as a full disk returns ENOSPC) used to name the hidden
// staging folder, gone by the time the message printed; it names the --out the user gave.
TEST(RenderCli, AWriteThatFailsNamesTheOutputNotTheStagingFolder) {
  const World& w = world();
  const fs::path dir = test::test_output_dir() / "full_disk";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cmd = "bash -c \"trap '' XFSZ; ulimit -f 50; exec " + std::string(TOPONAV_BINARY) + " render --trace " +
                          w.trace_of(0).string() + " --out " + (dir / "frames").string() + "\" > /dev/null 2> " +
                          (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream f(dir / "err.txt");
  const std::string err((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(err.rfind("toponav: " + (dir / "frames" / "frame_0000.png").string() + ": ", 0), 0u) << err;
  EXPECT_EQ(err.find(".tmp"), std::string::npos) << err;
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"err.txt"});  // no frames folder, no staging folder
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

TEST(RenderCli, ShardsOfAResultsFolderRenderEachTaggedEpisodeOnce) {
  const World& w = world();
  std::map<std::string, int> counts;
  for (const auto& o : w.outcomes)
    for (const auto& tag : o.tags) ++counts[tag];
  ASSERT_FALSE(counts.empty());
  const std::string tag = counts.begin()->first;
  std::map<std::string, int> rendered;  // video name -> how many shards wrote it
  for (int i = 0; i < 2; ++i) {
    const fs::path out = test::test_output_dir() / ("videos_shard" + std::to_string(i));
    fs::remove_all(out);
    ASSERT_EQ(run("render --results " + w.results.string() + " --filter " + tag + " --shard " + std::to_string(i) + "/2 --out " +
                  out.string()),
              0)
        << stderr_text();
    for (const auto& f : files_in(out)) ++rendered[fs::path(f).filename().string()];
  }
  int tagged = 0;
  for (const auto& o : w.outcomes)
    if (std::find(o.tags.begin(), o.tags.end(), tag) != o.tags.end()) {
      ++tagged;
      EXPECT_EQ(rendered[o.instr_id + ".mp4"], 1) << o.instr_id;
    }
  EXPECT_EQ(static_cast<int>(rendered.size()), tagged);
  const fs::path bad = test::test_output_dir() / "videos_bad_shard";
  EXPECT_NE(run("render --results " + w.results.string() + " --shard 2/2 --out " + bad.string()), 0);
  EXPECT_NE(stderr_text().find("--shard 2/2: I counts from 0"), std::string::npos) << stderr_text();
  EXPECT_NE(run("render --trace " + w.trace_of(0).string() + " --shard 0/2 --out " + bad.string()), 0);
  EXPECT_NE(stderr_text().find("--shard goes with --results"), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(bad));
}

TEST(GuiCli, WithoutADisplaySaysSoAndPointsToRender) {
  EXPECT_EQ(run("gui --trace " + world().trace_of(0).string(), "env -u DISPLAY -u WAYLAND_DISPLAY"), 1);
  const std::string err = stderr_text();
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("render"), std::string::npos) << err;
}

TEST(GuiCli, ResultsWindowUnderXvfbMatchesTheHeadlessFrame) {
  const World& w = world();
  const fs::path shot = test::test_output_dir() / "gui_results.png";
  const int rc = gui_screenshot("--results " + w.results.string(), shot);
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
  const engine::AgentModules modules = engine::AgentModules::resolve(cfg.spec, nullptr);
  const sim::Simulator world(w.building, engine::agent_simulator_config(cfg.spec, modules));
  engine::Agent agent(world, engine::GroundTruth::of(world), w.episodes.front(), 0, cfg, modules);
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

namespace {

/// The re-run's records equal the trace's, up to the precision traces keep.
void expect_same_steps(const std::vector<engine::StepRecord>& got, const std::vector<engine::StepRecord>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE("step " + std::to_string(i));
    EXPECT_EQ(got[i].viewpoint, want[i].viewpoint);
    EXPECT_EQ(got[i].chosen, want[i].chosen);
    EXPECT_EQ(got[i].teacher, want[i].teacher);
    EXPECT_EQ(got[i].room, want[i].room);
    EXPECT_EQ(got[i].graph.rooms.size(), want[i].graph.rooms.size());
    EXPECT_NEAR(engine::trace_round(got[i].stop_prob), want[i].stop_prob, 1e-9);
    ASSERT_EQ(got[i].candidates.size(), want[i].candidates.size());
    for (size_t c = 0; c < got[i].candidates.size(); ++c) {
      EXPECT_EQ(got[i].candidates[c].viewpoint, want[i].candidates[c].viewpoint);
      EXPECT_EQ(got[i].candidates[c].masked, want[i].candidates[c].masked);
      EXPECT_NEAR(engine::trace_round(got[i].candidates[c].prob), want[i].candidates[c].prob, 1e-9);
    }
  }
}

}  // namespace

TEST(ReplayBranching, ReRunFromTheTraceEqualsItAndAnOverrideBranchesFromStepK) {
  const World& w = world();
  int branched = 0;
  for (const fs::path& dir : {w.results, w.results_b}) {
    for (const auto& o : engine::load_outcomes(dir / "outcomes.json")) {
      const engine::Trace t = engine::load_trace(dir / "traces" / app::trace_file_name(o.instr_id));
      SCOPED_TRACE(t.agent + " " + t.instr_id);
      // the building as eval read it (from its files, as the window does), not the generator's
      // in-memory one: positions round-trip through JSON
      app::LiveSession s = app::LiveSession::from_trace(app::agent_for_trace(t, app::load_trace_building(t, "", toponav::test::fixture_furniture().textures())), t);
      expect_same_steps(s.rerun_steps(), t.steps);
      // override at the last step with a candidate the trace did not choose
      const int k = static_cast<int>(t.steps.size()) - 1;
      const engine::StepRecord& rec = t.steps[static_cast<size_t>(k)];
      int pick = -1;
      for (size_t c = 0; c < rec.candidates.size() && pick < 0; ++c)
        if (static_cast<int>(c) != rec.chosen) pick = static_cast<int>(c);
      if (pick < 0) continue;
      const std::string forced = rec.candidates[static_cast<size_t>(pick)].viewpoint;
      const int b = s.override_step(0, k, forced, 3);
      const app::Branch& br = s.branch(b);
      ASSERT_GE(br.trace.steps.size(), static_cast<size_t>(k) + 1);
      for (int i = 0; i < k; ++i) EXPECT_EQ(br.trace.steps[static_cast<size_t>(i)].viewpoint, t.steps[static_cast<size_t>(i)].viewpoint);
      EXPECT_EQ(br.trace.steps[static_cast<size_t>(k)].viewpoint, rec.viewpoint);
      EXPECT_TRUE(br.trace.steps[static_cast<size_t>(k)].forced);
      EXPECT_EQ(br.trace.steps[static_cast<size_t>(k)].chosen_viewpoint(), forced);
      if (br.trace.steps.size() > static_cast<size_t>(k) + 1) EXPECT_EQ(br.trace.steps[static_cast<size_t>(k) + 1].viewpoint, forced);
      EXPECT_EQ(s.branch(0).trace.steps.size(), t.steps.size());  // the recording is kept
      ++branched;
    }
  }
  EXPECT_GT(branched, 0);
  // a trace the agent would not have produced is refused, naming the episode
  engine::Trace bad = engine::load_trace(w.trace_of(0));
  engine::StepRecord& first = bad.steps.front();
  ASSERT_GE(first.candidates.size(), 1u);
  first.chosen = first.chosen == 0 && first.candidates.size() > 1 ? 1 : first.chosen == 0 ? -1 : 0;
  try {
    app::LiveSession::from_trace(app::agent_for_trace(bad, app::load_trace_building(bad, "", toponav::test::fixture_furniture().textures())), bad);
    ADD_FAILURE() << "a tampered trace replayed";
  } catch (const sim::Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not replay at step 0"), std::string::npos) << e.what();
  }
}

TEST(GuiCli, TwoResultsSideBySideFlipsFirstUnderXvfbMatchesTheHeadlessFrame) {
  const World& w = world();
  app::ResultsSession s(w.results, "", w.results_b);
  // the flips are diff's, listed first
  const auto a = engine::load_outcomes(w.results / "outcomes.json"), b = engine::load_outcomes(w.results_b / "outcomes.json");
  std::vector<std::string> flips;
  for (const auto& e : engine::diff_outcomes(a, b))
    if (e.change == engine::OutcomeChange::kFlip) flips.push_back(e.instr_id);
  ASSERT_FALSE(flips.empty()) << "no outcome flips between the random agent and G*,P*,M";
  EXPECT_EQ(s.list().first, flips);
  // and the browser's B − A line is diff's too
  ASSERT_TRUE(s.list().paired.has_value());
  const engine::PairedSrDifference paired = engine::paired_sr_difference(engine::diff_outcomes(a, b));
  EXPECT_EQ(s.list().paired->delta, paired.delta);
  EXPECT_EQ(s.list().paired->lo, paired.lo);
  EXPECT_GT(s.list().paired->delta, 0.0) << "G*,P*,M over the random agent";
  const std::vector<int> order = ui::filter_episodes(s.list(), "");
  for (size_t i = 0; i < flips.size(); ++i) EXPECT_EQ(s.list().outcomes[static_cast<size_t>(order[i])].instr_id, flips[i]);
  s.open(order.front());
  ASSERT_NE(s.trace_b(), nullptr);
  EXPECT_EQ(s.trace_b()->instr_id, s.trace().instr_id);
  EXPECT_NE(s.trace_b()->agent, s.trace().agent);
  ASSERT_NE(s.outcome_b(), nullptr);
  EXPECT_NE(s.outcome_b()->success, s.outcome()->success);

  const fs::path shot = test::test_output_dir() / "gui_compare.png";
  ASSERT_EQ(gui_screenshot("--results " + w.results.string() + " --results " + w.results_b.string(), shot), 0) << stderr_text();
  const cv::Mat window = cv::imread(shot.string());
  ASSERT_EQ(window.cols, 1280);
  // the same state headlessly: the browser, A's and B's views of the first flip at step 1
  app::HeadlessRenderer r;
  app::TraceFrames fa(r, s.trace(), s.building(), s.outcome()), fb(r, *s.trace_b(), s.building(), s.outcome_b());
  ui::EpisodeView va = fa.view(0), vb = fb.view(0);
  va.label = s.label_a();
  vb.label = s.label_b();
  ui::UiState ui;
  ui::FrameInput in;
  in.views[0] = &va;
  in.views[1] = &vb;
  in.view_count = 2;
  in.list = &s.list();
  const cv::Mat headless = r.render(in, ui);
  cv::imwrite((test::test_output_dir() / "compare_headless.png").string(), headless);
  const auto [mean, max] = test::image_diff(window, headless);
  EXPECT_LE(mean, 1.0) << "max " << max;
  // both views drawn: their header rows differ (A's and B's labels and agents)
  const ui::FrameLayout l = ui::frame_layout(in, 1280, 720);
  ASSERT_EQ(l.view_count, 2);
  auto rect = [](const ui::PanelRect& p) { return cv::Rect(static_cast<int>(p.x), static_cast<int>(p.y), static_cast<int>(p.w), static_cast<int>(p.h)); };
  const cv::Rect ha = rect(l.views[0].header), hb = rect(l.views[1].header);
  cv::Scalar m, sd;
  cv::meanStdDev(headless(hb), m, sd);
  EXPECT_GT(sd[0], 10.0);  // B's header is not blank
  const cv::Rect common(0, 0, std::min(ha.width, hb.width), std::min(ha.height, hb.height));
  EXPECT_GT(test::image_diff(headless(ha)(common), headless(hb)(common)).first, 1.0);
}

TEST(GuiCli, MoreThanTwoResultsIsAOneLineError) {
  const World& w = world();
  EXPECT_EQ(run("gui --results " + w.results.string() + " --results " + w.results.string() + " --results " + w.results.string(),
                "DISPLAY=:0"), 1);
  const std::string err = stderr_text();
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("--results"), std::string::npos) << err;
}

TEST(RenderCli, TweenWritesTheStatedMultipleOfFramesAndKeepsOnePngPerStep) {
  const World& w = world();
  // the shortest G*,P*,M episode that moves (the random agent may stop at once), to keep it quick
  fs::path trace;
  size_t steps = 1000;
  for (const auto& o : engine::load_outcomes(w.results_b / "outcomes.json")) {
    const fs::path p = w.results_b / "traces" / app::trace_file_name(o.instr_id);
    const size_t n = engine::load_trace(p).steps.size();
    if (n >= 2 && n < steps) trace = p, steps = n;
  }
  ASSERT_FALSE(trace.empty());
  const engine::Trace t = engine::load_trace(trace);
  ASSERT_GE(t.steps.size(), 2u);
  const fs::path out = test::test_output_dir() / "frames", video = test::test_output_dir() / "tween.mp4";
  fs::remove_all(out);
  ASSERT_EQ(run("render --trace " + trace.string() + " --out " + out.string() + " --video " + video.string() + " --tween 3"), 0)
      << stderr_text();
  EXPECT_EQ(files_in(out).size(), t.steps.size());  // in-between frames go to the video only
  EXPECT_EQ(decoded_frames(video), 3 * static_cast<int>(t.steps.size()));
  cv::VideoCapture cap(video.string());
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 6.0, 1e-6);  // 3 × 2 frames/s: as long as without --tween
  // an in-between frame: step 0's panels, the panorama seen a third of the way along the hop
  cv::Mat f0, f1, f3;
  ASSERT_TRUE(cap.read(f0) && cap.read(f1));
  cap.read(f3);
  cap.read(f3);  // step 1's own frame
  cv::imwrite((test::test_output_dir() / "tween_frame1.png").string(), f1);
  const cv::Mat step0 = cv::imread((out / "frame_0000.png").string());
  const ui::FrameLayout l = ui::frame_layout(ui::FrameInput{}, 1280, 720);
  const cv::Rect pano(static_cast<int>(l.views[0].panorama.x), static_cast<int>(l.views[0].panorama.y) + 30,
                      static_cast<int>(l.views[0].panorama.w), static_cast<int>(l.views[0].panorama.h) - 60);
  const cv::Rect scores(static_cast<int>(l.views[0].scores.x), static_cast<int>(l.views[0].scores.y),
                        static_cast<int>(l.views[0].scores.w), static_cast<int>(l.views[0].scores.h));
  // (both decoded, so both carry the encoder's losses)
  const double moved = test::image_diff(f1(pano), f0(pano)).first, kept = test::image_diff(f1(scores), f0(scores)).first;
  EXPECT_GT(moved, 0.5);       // the view moved
  EXPECT_GT(moved, 4 * kept);  // the decision shown is still step 0's
  EXPECT_LT(kept, 1.0);
  EXPECT_GT(test::image_diff(f3(pano), step0(pano)).first, moved);  // step 1's own frame: arrived
  EXPECT_NE(run("render --trace " + trace.string() + " --out " + (out / "x").string() + " --tween 0"), 0);
  EXPECT_NE(stderr_text().find("--tween"), std::string::npos);
}

TEST(RenderCli, OverrideRendersTheCounterfactualBranchBesideTheRecordingAsTheWindowDrawsThem) {
  const World& w = world();
  // the first G*,P*,M trace with a step offering a candidate it did not take
  fs::path trace_file;
  int k = -1;
  std::string pick;
  for (const auto& o : engine::load_outcomes(w.results_b / "outcomes.json")) {
    const engine::Trace t = engine::load_trace(w.results_b / "traces" / app::trace_file_name(o.instr_id));
    for (size_t s = 0; s < t.steps.size() && k < 0; ++s)
      for (size_t c = 0; c < t.steps[s].candidates.size() && k < 0; ++c)
        if (static_cast<int>(c) != t.steps[s].chosen) k = static_cast<int>(s), pick = t.steps[s].candidates[c].viewpoint;
    if (k >= 0) {
      trace_file = w.results_b / "traces" / app::trace_file_name(o.instr_id);
      break;
    }
  }
  ASSERT_GE(k, 0);
  const fs::path out = test::test_output_dir() / "override";
  ASSERT_EQ(run("render --trace " + trace_file.string() + " --override " + std::to_string(k) + ":" + pick.substr(0, 6) +
                " --out " + out.string()), 0) << stderr_text();
  // the same branch the window makes, drawn as the window draws two views
  const engine::Trace t = engine::load_trace(trace_file);
  const auto building = app::load_trace_building(t, "", toponav::test::fixture_furniture().textures());
  app::LiveSession s = app::LiveSession::from_trace(app::agent_for_trace(t, building), t);
  const int b = s.override_step(0, k, pick);
  const engine::Trace& branch = s.branch(b).trace;
  EXPECT_EQ(branch.steps[static_cast<size_t>(k)].chosen_viewpoint(), pick);
  const int n = static_cast<int>(std::max(t.steps.size(), branch.steps.size()));
  EXPECT_EQ(static_cast<int>(files_in(out).size()), n);
  app::HeadlessRenderer r;
  app::TraceFrames fa(r, t, building), fb(r, branch, building);
  for (int step : {k, n - 1}) {
    ui::EpisodeView va = fa.view(std::min(step, fa.steps() - 1)), vb = fb.view(std::min(step, fb.steps() - 1));
    va.label = "recorded";
    vb.label = s.branch(b).name;
    ui::UiState ui;
    ui.step = step;
    ui::FrameInput in;
    in.views[0] = &va;
    in.views[1] = &vb;
    in.view_count = 2;
    const cv::Mat expected = r.render(in, ui).clone();
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", step);
    const cv::Mat got = cv::imread((out / name).string());
    ASSERT_FALSE(got.empty()) << name;
    const auto [mean, max] = test::image_diff(got, expected);
    EXPECT_LE(mean, 0.5) << name << " max " << max;
  }
  // bad overrides: one line naming the problem, nothing written
  const fs::path never = test::test_output_dir() / "never";
  EXPECT_EQ(run("render --trace " + trace_file.string() + " --override 99:STOP --out " + never.string()), 1);
  EXPECT_NE(stderr_text().find("past the trace's last step"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("render --trace " + trace_file.string() + " --override " + std::to_string(k) + ":zzzz --out " + never.string()), 1);
  EXPECT_NE(stderr_text().find("no candidate of step " + std::to_string(k) + " starts with 'zzzz'"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("render --trace " + trace_file.string() + " --override x --out " + never.string()), 1);
  EXPECT_FALSE(fs::exists(never));
}

TEST(RenderCli, TwoResultsOfOneEpisodeSideBySideMatchTheHeadlessCompareFrame) {
  const World& w = world();
  const std::string id = engine::load_outcomes(w.results / "outcomes.json").front().instr_id;
  const fs::path out = test::test_output_dir() / "pair", video = test::test_output_dir() / "pair.mp4";
  ASSERT_EQ(run("render --results " + w.results.string() + " --results " + w.results_b.string() + " --episode " + id +
                " --out " + out.string() + " --video " + video.string()), 0) << stderr_text();
  const engine::Trace ta = engine::load_trace(w.results / "traces" / app::trace_file_name(id));
  const engine::Trace tb = engine::load_trace(w.results_b / "traces" / app::trace_file_name(id));
  const int n = static_cast<int>(std::max(ta.steps.size(), tb.steps.size()));
  EXPECT_EQ(static_cast<int>(files_in(out).size()), n);
  EXPECT_EQ(decoded_frames(video), n);
  // frame 0 against the two views composed headlessly (as gui --results A --results B draws them)
  app::HeadlessRenderer r;
  const auto building = app::load_trace_building(ta, "", toponav::test::fixture_furniture().textures());
  const auto oa = engine::load_outcomes(w.results / "outcomes.json"), ob = engine::load_outcomes(w.results_b / "outcomes.json");
  auto find = [&](const std::vector<engine::Outcome>& v) { return &*std::find_if(v.begin(), v.end(), [&](const auto& o) { return o.instr_id == id; }); };
  app::TraceFrames fa(r, ta, building, find(oa)), fb(r, tb, building, find(ob));
  ui::EpisodeView va = fa.view(0), vb = fb.view(0);
  va.label = "A: " + ta.agent + " (" + w.results.filename().string() + ")";
  vb.label = "B: " + tb.agent + " (" + w.results_b.filename().string() + ")";
  ui::UiState ui;
  ui::FrameInput in;
  in.views[0] = &va;
  in.views[1] = &vb;
  in.view_count = 2;
  const cv::Mat expected = r.render(in, ui).clone();
  const cv::Mat got = cv::imread((out / "frame_0000.png").string());
  ASSERT_FALSE(got.empty());
  const auto [mean, max] = test::image_diff(got, expected);
  EXPECT_LE(mean, 0.5) << "max " << max;
  // two runs without --episode, or an unknown episode: one-line errors
  EXPECT_EQ(run("render --results " + w.results.string() + " --results " + w.results_b.string() + " --out " +
                (test::test_output_dir() / "never").string()), 1);
  EXPECT_NE(stderr_text().find("need --episode"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("render --results " + w.results.string() + " --episode nope_0 --out " + (test::test_output_dir() / "never").string()), 1);
  EXPECT_NE(stderr_text().find("no episode 'nope_0'"), std::string::npos) << stderr_text();
}
