// toponav bench: the debugger — a headless frame, episode videos, time to the first frame.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "app/bench/bench_common.h"
#include "app/debugger/episode_video.h"
#include "app/debugger/h264_encoder.h"
#include "app/debugger/headless_renderer.h"
#include "app/debugger/trace_frames.h"
#include "app/learned_models.h"
#include "engine/agent.h"
#include "engine/trace.h"
#include "sim/building_io.h"

namespace toponav::app {
namespace {

/// The debugger's bench episode: the bench building written to a temp folder, and the longest
/// of a few G*,P*,M runs on it saved as a trace there (the agent moves every step, so every
/// frame of its video renders a new panorama).
struct DebuggerBench {
  std::filesystem::path root, trace_file;
  engine::Trace trace;                //!< the longest run
  std::vector<engine::Trace> traces;  //!< every run (a results directory's worth)
  std::shared_ptr<const sim::Building> building;

  explicit DebuggerBench(std::shared_ptr<const sim::Building> b) : building(std::move(b)) {
    namespace fs = std::filesystem;
    root = fs::temp_directory_path() / ("toponav_bench_ui_" + std::to_string(::getpid()));
    fs::remove_all(root);
    sim::write_building(*building, root / building->id);
    engine::AgentConfig cfg;
    cfg.spec = engine::AgentSpec::parse("G*,P*,M");
    cfg.max_steps = 30;
    const auto modules = shipped_modules(cfg.spec);
    const sim::Simulator world(building, engine::agent_simulator_config(cfg.spec, modules));
    const auto truth = engine::GroundTruth::of(world);
    for (const engine::Episode& e : bench_episodes(*building, 12)) {
      engine::Agent agent(world, truth, e, 0, cfg, modules);
      engine::Trace t = engine::trace_header(root, e, 0, cfg, modules.slot_names(cfg.spec));
      while (!agent.done()) t.steps.push_back(agent.step());
      engine::record_result(t, agent);
      if (t.steps.size() > trace.steps.size()) trace = t;
      traces.push_back(std::move(t));
    }
    trace_file = root / "trace.json";
    engine::save_trace(trace, trace_file);
  }
  ~DebuggerBench() {
    std::error_code ec;
    std::filesystem::remove_all(root, ec);
  }
};

DebuggerBench& debugger_bench(std::shared_ptr<const sim::Building> b) {
  static DebuggerBench d(std::move(b));
  return d;
}

/// One 1280×720 frame of every panel at the same step: ImGui + llvmpipe + read-back, no ray cast.
void bm_debugger_frame(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  DebuggerBench& d = debugger_bench(b);
  HeadlessRenderer r;
  TraceFrames frames(r, d.trace, d.building);
  frames.frame(0);
  for (auto _ : state) benchmark::DoNotOptimize(frames.frame(0).data);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// `render --trace --video` without PNGs, per episode: a panorama ray cast, the panels, the
/// read-back and the H.264 encode of every step, the file finished and renamed.
void bm_debugger_video(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  DebuggerBench& d = debugger_bench(b);
  HeadlessRenderer r;
  const auto video = d.root / "bench.mp4";
  const int last = static_cast<int>(d.trace.steps.size()) - 1;
  RenderTimings sum;
  for (auto _ : state) {
    const RenderTimings t = render_trace(r, d.trace, d.building, nullptr, 0, last, {}, video, 2.0, std::chrono::steady_clock::now());
    sum.draw += t.draw;
    sum.encode += t.encode;
    sum.finish += t.finish;
    sum.frames += t.frames;
  }
  // where the wall time goes, per frame: drawing (ray cast, panels, read-back), waiting for the
  // encoder's queue, finishing the file (x264's look-ahead frames are encoded at the end)
  const double n = std::max(1, sum.frames);
  state.counters["draw_ms"] = sum.draw * 1e3 / n;
  state.counters["wait_ms"] = sum.encode * 1e3 / n;
  state.counters["finish_ms"] = sum.finish * 1e3 / n;
  state.counters["frames"] = static_cast<double>(last + 1);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * (last + 1),
                                                  benchmark::Counter::kIsRate);
}

/// `render --results DIR` without a filter: one video per episode, back to back (an episode's
/// video finishes encoding while the next one draws).
void bm_debugger_videos(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  DebuggerBench& d = debugger_bench(b);
  HeadlessRenderer r;
  int frames = 0;
  for (auto _ : state) {
    PendingVideo pending;
    for (size_t i = 0; i < d.traces.size(); ++i) {
      const engine::Trace& t = d.traces[i];
      frames += render_trace(r, t, d.building, nullptr, 0, static_cast<int>(t.steps.size()) - 1, {},
                             d.root / ("bench_" + std::to_string(i) + ".mp4"), 2.0, std::chrono::steady_clock::now(), &pending)
                    .frames;
    }
    pending.wait();
  }
  state.counters["episodes"] = static_cast<double>(d.traces.size());
  state.counters["frames"] = static_cast<double>(frames) / std::max<double>(1.0, static_cast<double>(state.iterations()));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

/// What `render --trace FILE --step 0` does before its first frame is in memory: read the trace,
/// load the building (mesh included; no cache), build its Embree scene, set up OSMesa and ImGui,
/// render the panorama and the frame (plus the unseen warm-up frame).
void bm_debugger_first_frame(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  DebuggerBench& d = debugger_bench(b);
  for (auto _ : state) {
    const engine::Trace t = engine::load_trace(d.trace_file);
    auto building = std::make_shared<const sim::Building>(sim::load_building(std::filesystem::path(t.buildings_root) / t.building, true,
                                                                                      b->mesh->textures));
    HeadlessRenderer r;
    TraceFrames frames(r, t, building);
    benchmark::DoNotOptimize(frames.frame(0).data);
  }
}

/// The encoder alone: 1280×720 debugger frames of the bench episode (each step's) through
/// libx264 at one preset, one thread, as VideoFile's encoder thread runs it.
void bm_h264_encode(benchmark::State& state, std::shared_ptr<const sim::Building> b, std::string preset) {
  DebuggerBench& d = debugger_bench(b);
  HeadlessRenderer r;
  TraceFrames frames(r, d.trace, d.building);
  std::vector<cv::Mat> images;
  for (int k = 0; k < static_cast<int>(d.trace.steps.size()); ++k) images.push_back(frames.frame(k).clone());
  const auto file = d.root / ("encode_" + preset + ".mp4");
  H264Settings settings;
  settings.preset = preset;
  size_t n = 0;
  for (auto _ : state) {
    H264Encoder enc(file, images[0].cols, images[0].rows, 2.0, settings);
    for (const cv::Mat& m : images) enc.write(m.data, m.step);
    enc.finish();
    n += images.size();
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}

}  // namespace

void register_debugger_benchmarks(std::shared_ptr<const sim::Building> b) {
  benchmark::RegisterBenchmark("debugger/frame_1280x720_same_step", bm_debugger_frame, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("debugger/video_episode_h264_no_png", bm_debugger_video, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("debugger/videos_of_12_episodes_h264_no_png", bm_debugger_videos, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("debugger/time_to_first_frame", bm_debugger_first_frame, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  for (const char* preset : {"medium", "veryfast", "ultrafast"})
    benchmark::RegisterBenchmark((std::string("debugger/h264_encode_1280x720/") + preset).c_str(), bm_h264_encode, b, std::string(preset))
        ->UseRealTime()->Unit(benchmark::kMillisecond);
}

}  // namespace toponav::app
