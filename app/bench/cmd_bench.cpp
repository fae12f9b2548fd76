// toponav bench: Google Benchmark timings of the renderer, generator, agent and models/ (flags such as --benchmark_filter pass
// through). The building is TOPONAV_BENCH_BUILDING (a building directory) when set, else the
// first generated train building of seed 0.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "app/learned_models.h"
#include "engine/learned_perception.h"
#include "models/same_room.h"
#include "app/resources.h"
#include "engine/agent.h"
#include "engine/evaluation.h"
#include "engine/geodesic.h"
#include "sim/procgen/geometry_builder.h"
#include "sim/procgen/generator.h"
#include "sim/navigability.h"

#include <unistd.h>
#include <xmmintrin.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "engine/room_classifier_input.h"
#include "models/conv.h"
#include "models/room_classifier_training.h"
#include "models/layers.h"
#include "models/losses.h"
#include "models/ops.h"
#include "models/optim.h"
#include "models/parallel.h"
#include "sim/render/panorama_renderer.h"
#include "sim/ray_scene.h"
#include "app/debugger/episode_video.h"
#include "app/debugger/headless_renderer.h"
#include "app/debugger/trace_frames.h"
#include "engine/trace.h"
#include "engine/learned_prediction.h"
#include "engine/predictor_training.h"
#include "models/cggn.h"
#include "models/view_net.h"
#include "engine/view_features.h"
#include "sim/room_graph.h"

namespace toponav::app {
namespace {

constexpr int kWidth = 512, kHeight = 256;

/// The furniture every generated bench building is furnished from (loaded once by cmd_bench).
using Furniture = std::shared_ptr<const sim::FurnitureLibrary>;

std::shared_ptr<const sim::Building> bench_building(const Furniture& furniture) {
  if (const char* dir = std::getenv("TOPONAV_BENCH_BUILDING"); dir && *dir) {
    auto b = std::make_shared<sim::Building>(sim::load_building(dir, true, furniture->textures()));
    if (!b->has_geometry()) throw sim::Error(dir, "no mesh: graph-only building");
    return b;
  }
  return std::make_shared<sim::Building>(sim::generate_building("train", 0, 0, *furniture));
}

/// Camera positions: every included viewpoint, so the figure averages over views.
std::vector<Eigen::Vector3f> cameras(const sim::Building& b) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& v : b.nav.viewpoints)
    if (v.included) out.push_back(v.position.cast<float>());
  if (out.empty()) out.push_back(Eigen::Vector3f(0, 0, 1.5f));
  return out;
}

/// One panorama (RGB + depth + region and object ids) per iteration; arg 0 = threads.
void bm_panorama(benchmark::State& state, std::shared_ptr<const sim::Building> b, sim::RenderConfig cfg) {
  cfg.threads = static_cast<int>(state.range(0));
  const sim::PanoramaRenderer renderer(*b, cfg);
  const auto cams = cameras(*b);
  sim::RenderOutput out;  // reused, as a simulator stepping through views would
  size_t i = 0;
  for (auto _ : state) {
    renderer.render_panorama_into(out, cams[i++ % cams.size()], 0.0, kWidth, kHeight);
    benchmark::DoNotOptimize(out.rgb.data());
  }
  state.counters["panos/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate);
  state.counters["Mrays/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kWidth * kHeight * 1e-6, benchmark::Counter::kIsRate);
}

sim::RenderConfig shading(sim::Shading s, bool shadows = true) {
  sim::RenderConfig c;
  c.shading = s;
  c.lit.shadows = shadows;
  return c;
}

/// The reference for the renderer's primary pass: the same 512×256 panorama rays (4×4 tiles,
/// directions precomputed) through RayScene::intersect16 — the bare rtcIntersect16 wrapper — on
/// the same scene and threads, with nothing else done per ray. arg 0 = threads.
void bm_raw_intersect16(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  const int threads = static_cast<int>(state.range(0));
  const sim::PanoramaRenderer renderer(*b, shading(sim::Shading::kNone));
  const sim::RayScene& scene = renderer.scene();
  struct alignas(64) Packet {
    float dx[16], dy[16], dz[16];
    int valid[16];
  };
  std::vector<Packet> packets;  // tile rows of kWidth / 4 packets
  for (int y0 = 0; y0 < kHeight; y0 += 4)
    for (int x0 = 0; x0 < kWidth; x0 += 4) {
      Packet p;
      for (int i = 0; i < 16; ++i) {
        const Eigen::Vector3f d = sim::panorama_direction(x0 + i % 4, y0 + i / 4, kWidth, kHeight, 0.0);
        p.dx[i] = d.x(), p.dy[i] = d.y(), p.dz[i] = d.z(), p.valid[i] = 1;
      }
      packets.push_back(p);
    }
  const int per_row = kWidth / 4, rows = kHeight / 4;
  const auto cams = cameras(*b);
  size_t c = 0;
  for (auto _ : state) {
    const Eigen::Vector3f o = cams[c++ % cams.size()];
    std::atomic<int> next{0};
    auto work = [&] {
      _mm_setcsr(_mm_getcsr() | 0x8040u);  // FTZ | DAZ, as the renderer's threads
      alignas(64) float ox[16], oy[16], oz[16], t[16], nx[16], ny[16], nz[16];
      alignas(64) int tri[16];
      std::fill_n(ox, 16, o.x());
      std::fill_n(oy, 16, o.y());
      std::fill_n(oz, 16, o.z());
      for (int r = next++; r < rows; r = next++)
        for (int k = 0; k < per_row; ++k) {
          const Packet& p = packets[static_cast<size_t>(r) * per_row + k];
          scene.intersect16(p.valid, ox, oy, oz, p.dx, p.dy, p.dz, t, tri, nx, ny, nz);
          benchmark::DoNotOptimize(tri[0]);
        }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
  }
  state.counters["Mrays/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kWidth * kHeight * 1e-6, benchmark::Counter::kIsRate);
}

/// Renderer construction: Embree scene build and commit plus per-triangle tables.
void bm_scene_build(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  for (auto _ : state) {
    sim::PanoramaRenderer renderer(*b);
    benchmark::DoNotOptimize(&renderer);
  }
  state.counters["triangles"] = static_cast<double>(b->mesh->num_triangles());
}

/// Plan + geometry of a generated building (no viewpoints); iterations walk over k.
void bm_generate_geometry(benchmark::State& state, Furniture furniture) {
  int k = 0;
  for (auto _ : state) {
    const sim::Layout L = sim::generate_layout("train", 0, k++ % 61, 0, *furniture);
    sim::Building b = sim::build_geometry(L, *furniture);
    benchmark::DoNotOptimize(b.mesh->num_triangles());
  }
}

/// Viewpoint placement and the unobstructed / visible matrices by ray casting, per building.
void bm_navigability(benchmark::State& state, Furniture furniture) {
  std::vector<std::pair<sim::Layout, sim::Building>> plans;
  for (int k = 0; k < 16; ++k) {
    sim::Layout L = sim::generate_layout("train", 0, k, 0, *furniture);
    sim::Building b = sim::build_geometry(L, *furniture);
    plans.emplace_back(std::move(L), std::move(b));
  }
  size_t i = 0;
  for (auto _ : state) {
    auto& [L, b] = plans[i++ % plans.size()];
    sim::compute_navigability(b, L);
    benchmark::DoNotOptimize(b.nav.size());
  }
}

/// The whole of `gen` for one building: plan, geometry, navigability (with retries), files.
void bm_generate_building(benchmark::State& state, Furniture furniture) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("toponav_bench_" + std::to_string(::getpid()));
  int k = 0;
  for (auto _ : state) {
    const sim::Building b = sim::generate_building("train", 0, k++ % 61, *furniture);
    sim::write_building(b, dir / b.id);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

/// A building of the default test split with at least `rooms` rooms (the 30-room graph).
std::shared_ptr<const sim::Building> building_with_rooms(int rooms, const Furniture& furniture) {
  for (int k = 0;; ++k) {
    auto b = std::make_shared<const sim::Building>(sim::generate_building("test", 0, k, *furniture));
    if (static_cast<int>(b->regions.size()) >= rooms || k > 200) return b;
  }
}

/// Area-goal episodes on one building: starts spread over its viewpoints, every goal type.
std::vector<engine::Episode> bench_episodes(const sim::Building& b, int count) {
  std::vector<engine::Episode> out;
  const std::string goals = "kbahlodef";
  for (int i = 0; static_cast<int>(out.size()) < count && i < 100 * count; ++i) {
    const char goal = goals[i % goals.size()];
    const int start = (i * 13) % b.nav.size();
    const auto targets = engine::viewpoints_of_type(b.nav, goal);
    if (targets.empty() || b.nav.viewpoints[start].region_code == goal) continue;
    engine::Episode e;
    e.scan = b.id;
    e.path_id = b.id + "-" + std::to_string(i);
    e.instructions = {"go to the room"};
    e.goal_region_label = goal;
    for (int v : engine::shortest_path(b.nav, start, targets)) e.path.push_back(b.nav.viewpoints[v].id);
    if (!e.path.empty()) out.push_back(e);
  }
  return out;
}

/// One agent step (perceive, map, predict, navigate, act; no rendering) on a ≥ 30-room building.
void bm_agent_step(benchmark::State& state, const std::string& spec, Furniture furniture) {
  const auto b = building_with_rooms(30, furniture);
  const auto episodes = bench_episodes(*b, 64);
  engine::AgentConfig cfg;
  cfg.spec = engine::AgentSpec::parse(spec);
  cfg.max_steps = 50;
  const auto modules = shipped_modules(cfg.spec);
  const sim::Simulator world(b, engine::agent_simulator_config(cfg.spec, modules));
  const auto truth = engine::GroundTruth::of(world);
  size_t e = 0;
  auto agent = std::make_unique<engine::Agent>(world, truth, episodes[e], 0, cfg, modules);
  for (auto _ : state) {
    if (agent->done()) {
      state.PauseTiming();
      e = (e + 1) % episodes.size();
      agent = std::make_unique<engine::Agent>(world, truth, episodes[e], 0, cfg, modules);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(agent->step());
  }
  state.counters["rooms"] = static_cast<double>(b->regions.size());
  state.counters["viewpoints"] = b->nav.size();
}

/// One step of the learned agent (G,P,M: room classifier + views + same-room + CGGN + navigator)
/// on a 30-room building with its panoramas rendered beforehand (a panorama cache warmed on every
/// viewpoint), so the figure is the compute only. Each episode gets fresh learned modules, so
/// every first visit runs the classifier (eval shares them across episodes and memoises more).
void bm_agent_step_learned(benchmark::State& state, Furniture furniture) {
  const auto b = building_with_rooms(30, furniture);
  const auto episodes = bench_episodes(*b, 64);
  engine::AgentConfig cfg;
  cfg.spec = engine::AgentSpec::parse("G,P,M");
  cfg.max_steps = 50;
  models::set_num_threads(1);
  auto modules = shipped_modules(cfg.spec);
  sim::SimulatorConfig sc = engine::agent_simulator_config(cfg.spec, modules);
  sc.cache_bytes = size_t{1} << 30;
  const sim::Simulator world(b, sc);
  {
    sim::Simulator warm(world);
    for (const sim::Viewpoint& v : b->nav.viewpoints)
      if (v.included) benchmark::DoNotOptimize(warm.reset({v.id, 0.0}).world_panorama->get().rgb.data());
  }
  const auto truth = engine::GroundTruth::of(world);
  size_t e = 0;
  auto agent = std::make_unique<engine::Agent>(world, truth, episodes[e], 0, cfg, modules);
  for (auto _ : state) {
    if (agent->done()) {
      state.PauseTiming();
      e = (e + 1) % episodes.size();
      modules = shipped_modules(cfg.spec);
      agent = std::make_unique<engine::Agent>(world, truth, episodes[e], 0, cfg, modules);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(agent->step());
  }
  models::set_num_threads(0);
  state.counters["rooms"] = static_cast<double>(b->regions.size());
}

/// `toponav eval` with oracle perception (G*,P*,M; no rendering), traces and files included.
void bm_eval_oracle(benchmark::State& state, Furniture furniture) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("toponav_bench_eval_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::vector<engine::Episode> all;
  for (int k = 0; k < 4; ++k) {
    const sim::Building b = sim::generate_building("test", 0, k, *furniture);
    sim::write_building(b, root / "buildings" / b.id);
    const auto eps = bench_episodes(b, 100);
    all.insert(all.end(), eps.begin(), eps.end());
  }
  engine::save_episodes(all, root / "episodes.json");
  engine::EvalConfig cfg;
  cfg.buildings = root / "buildings";
  cfg.episodes = root / "episodes.json";
  cfg.agent.spec = engine::AgentSpec::parse("G*,P*,M");
  cfg.threads = static_cast<int>(state.range(0));
  cfg.out = root / "results";
  for (auto _ : state) benchmark::DoNotOptimize(engine::run_eval(cfg).entries);
  state.counters["episodes/s"] = benchmark::Counter(static_cast<double>(state.iterations() * all.size()),
                                                    benchmark::Counter::kIsRate);
  fs::remove_all(root);
}


// ---- furniture: instanced vs flat ray casting (sim/ray_scene.h) --------------------------------

/// Embree scene build of the bench building's mesh; arg 0 = 0 instanced (each furniture model
/// traced once), 1 flat (every triangle copied, the reference).
void bm_furniture_scene_build(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  const auto mode = state.range(0) ? sim::Instancing::kFlat : sim::Instancing::kInstanced;
  size_t traced = 0;
  for (auto _ : state) {
    const sim::RayScene scene(*b->mesh, false, mode);
    traced = scene.traced_triangles();
  }
  state.counters["traced_triangles"] = static_cast<double>(traced);
  state.counters["instances"] = static_cast<double>(b->mesh->instances.size());
}

/// One 512×256 panorama's primary rays as 4×4 packets on one thread through RayScene::intersect16,
/// from every viewpoint in turn; arg 0 as above.
void bm_furniture_primary(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  const auto mode = state.range(0) ? sim::Instancing::kFlat : sim::Instancing::kInstanced;
  const sim::RayScene scene(*b->mesh, false, mode);
  _mm_setcsr(_mm_getcsr() | 0x8040u);  // FTZ | DAZ, as the renderer's threads
  std::vector<Eigen::Vector3f> dirs;
  for (int y0 = 0; y0 < kHeight; y0 += 4)
    for (int x0 = 0; x0 < kWidth; x0 += 4)
      for (int i = 0; i < 16; ++i) dirs.push_back(sim::panorama_direction(x0 + i % 4, y0 + i / 4, kWidth, kHeight, 0.0));
  const auto cams = cameras(*b);
  alignas(64) int valid[16];
  alignas(64) float ox[16], oy[16], oz[16], dx[16], dy[16], dz[16], t[16], nx[16], ny[16], nz[16];
  alignas(64) int tri[16];
  std::fill_n(valid, 16, 1);
  size_t c = 0, furniture = 0, hits = 0;
  for (auto _ : state) {
    const Eigen::Vector3f o = cams[c++ % cams.size()];
    std::fill_n(ox, 16, o.x());
    std::fill_n(oy, 16, o.y());
    std::fill_n(oz, 16, o.z());
    for (size_t p = 0; p < dirs.size(); p += 16) {
      for (int i = 0; i < 16; ++i) dx[i] = dirs[p + i].x(), dy[i] = dirs[p + i].y(), dz[i] = dirs[p + i].z();
      scene.intersect16(valid, ox, oy, oz, dx, dy, dz, t, tri, nx, ny, nz);
      for (int i = 0; i < 16; ++i)
        if (tri[i] >= 0) ++hits, furniture += b->mesh->tri_object[static_cast<size_t>(tri[i])] >= 0;
    }
  }
  state.counters["Mrays/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * kWidth * kHeight * 1e-6,
                                                 benchmark::Counter::kIsRate);
  state.counters["furniture_%"] = hits ? 100.0 * static_cast<double>(furniture) / static_cast<double>(hits) : 0.0;
}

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

// ---- models/: training-step costs ---------------------------------------------------------------

/// Conv2d 3×3 (16 → 32 channels, padding 1) forward and backward on a batch of 8 images of
/// 16×64×128; arg 0 = threads (models::parallel_for over the batch).
void bm_conv2d_fwd_bwd(benchmark::State& state) {
  models::set_num_threads(static_cast<int>(state.range(0)));
  models::Rng rng(0);
  const models::Conv2d conv(16, 32, {3, 1, 1}, rng);
  const models::Var x = models::constant(models::init_tensor({8, 16, 64, 128}, 1, 1, models::Init::kXavier, rng));
  for (auto _ : state) {
    models::zero_grad({conv.weight, conv.bias});
    models::backward(models::mean(conv(x)));
    benchmark::DoNotOptimize(conv.weight->grad.data.data());
  }
  models::set_num_threads(0);
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations() * 8), benchmark::Counter::kIsRate);
}

/// One Adam step of an MLP 512-256-128-2 on a batch of 64 (forward, cross-entropy, backward, update).
void bm_mlp_step(benchmark::State& state) {
  models::Rng rng(0);
  const models::MLP mlp({512, 256, 128, 2}, rng);
  models::Adam opt(models::values_of(mlp.params()));
  const models::Var x = models::constant(models::init_tensor({64, 512}, 1, 1, models::Init::kXavier, rng));
  std::vector<int> y(64);
  for (size_t i = 0; i < y.size(); ++i) y[i] = static_cast<int>(i % 2);
  for (auto _ : state) {
    opt.zero_grad();
    models::backward(models::cross_entropy(mlp(x), y));
    opt.step();
  }
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(state.iterations() * 64), benchmark::Counter::kIsRate);
}

/// Same-room scores of one new camera against 16 earlier ones (both orders each, as the agent
/// scores them; 1 thread): the shipped same-room MLP, or a fresh default one.
void bm_same_room_scores(benchmark::State& state) {
  const auto f = resources_dir() / "models" / engine::kSameRoomFile;
  models::Rng rng(0);
  const models::SameRoomNet net = std::filesystem::exists(f) ? models::SameRoomNet::load(f) : models::SameRoomNet({}, rng);
  std::vector<float> feats(static_cast<size_t>(17 * net.config().feature_dim));
  for (float& v : feats) v = static_cast<float>(rng.normal());
  std::vector<models::CameraInput> others;
  for (int i = 1; i <= 16; ++i)
    others.push_back({feats.data() + static_cast<size_t>(i) * net.config().feature_dim, {float(i), 0.5f * i, 1.5f}});
  const models::CameraInput here{feats.data(), {0, 0, 1.5f}};
  for (auto _ : state) benchmark::DoNotOptimize(net.scores(here, others).data());
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(state.iterations() * 16), benchmark::Counter::kIsRate);
}

/// The shipped room classifier (resources/models), or the default architecture when none is shipped.
models::RoomClassifier bench_room_classifier() {
  const auto f = resources_dir() / "models" / engine::kRoomClassifierFile;
  if (std::filesystem::exists(f)) return models::RoomClassifier::load(f);
  std::fprintf(stderr, "bench: %s missing; timing a fresh default room classifier\n", f.c_str());
  return models::RoomClassifier(models::RoomClassifierConfig{});
}

/// Room-classifier inference on one lit 512×256 panorama of the bench building (box filter to
/// the input size, forward, softmax, spread onto region codes), 1 thread.
void bm_room_classifier_infer(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  models::set_num_threads(1);
  const models::RoomClassifier model = bench_room_classifier();
  const sim::PanoramaRenderer r(*b);
  const sim::RenderOutput pano = r.render_panorama(b->nav.viewpoints.front().position.cast<float>(), 0.0, 512, 256);
  for (auto _ : state) benchmark::DoNotOptimize(engine::classify_panorama(model, pano).feature.data());
  models::set_num_threads(0);
}

/// The views towards 5 candidates of one panorama with the shipped view model: rows pooled from
/// the classifier's feature map (already computed for the camera), then one MLP pass; 1 thread.
void bm_views_5_candidates(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  models::set_num_threads(1);
  const models::RoomClassifier model = bench_room_classifier();
  const auto f = resources_dir() / "models" / engine::kViewModelFile;
  models::Rng rng(0);
  models::ViewNetConfig vc;
  vc.input_dim = engine::view_row_dim(model.feature_dim());
  vc.classes = model.classes();
  const models::ViewNet net = std::filesystem::exists(f) ? models::ViewNet::load(f) : models::ViewNet(vc, rng);
  const sim::PanoramaRenderer r(*b);
  const sim::RenderOutput pano = r.render_panorama(b->nav.viewpoints.front().position.cast<float>(), 0.0, 512, 256);
  const engine::FeatureMap map = engine::classify_panorama(model, pano).map;
  std::vector<sim::Candidate> cands(5);
  for (int i = 0; i < 5; ++i) cands[static_cast<size_t>(i)].heading = 1.2 * i, cands[static_cast<size_t>(i)].distance = 1.0 + i;
  for (auto _ : state) benchmark::DoNotOptimize(engine::classify_views(net, map, cands).data());
  models::set_num_threads(0);
}

/// Room-classifier training throughput (the shipped architecture, batch 32, focal loss, Adam,
/// augmentation): one epoch over 64 random images per iteration; arg 0 = threads.
void bm_room_classifier_train(benchmark::State& state) {
  models::set_num_threads(static_cast<int>(state.range(0)));
  const models::RoomClassifierConfig cfg = bench_room_classifier().config();
  models::ImageSet data;
  data.width = cfg.width, data.height = cfg.height;
  models::Rng rng(0);
  for (int i = 0; i < 64; ++i) {
    for (size_t k = 0; k < data.image_values(); ++k) data.sums.push_back(static_cast<uint16_t>(rng.index(256)));
    data.labels.push_back(i % cfg.num_classes());
  }
  models::RoomClassifier model(cfg, 0);
  models::RoomTrainConfig t;
  t.epochs = 1;
  for (auto _ : state) models::train_room_classifier(model, data, t);
  models::set_num_threads(0);
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations() * 64), benchmark::Counter::kIsRate);
}

/// The shipped graph predictor (resources/models), or the default architecture when none is shipped.
models::Cggn bench_predictor() {
  const auto f = resources_dir() / "models" / engine::kPredictorFile;
  if (std::filesystem::exists(f)) return models::Cggn::load(f);
  std::fprintf(stderr, "bench: %s missing; timing a fresh default graph predictor\n", f.c_str());
  models::Rng rng(0);
  return models::Cggn(models::CggnConfig{}, rng);
}

/// CGGN inference (the agent's call) on a 30-room observed graph — a tree of walked rooms with
/// fused soft distributions — generating B rooms, 1 thread.
void bm_cggn_infer_30_rooms(benchmark::State& state) {
  models::set_num_threads(1);
  const models::Cggn net = bench_predictor();
  const int C = net.config().classes;
  models::Rng rng(1);
  models::CggnGraph g;
  g.observed = 30;
  for (int i = 1; i < 30; ++i) g.edges.emplace_back(rng.index(i), i);
  for (int i = 0; i < 30; ++i) {
    std::vector<float> p(static_cast<size_t>(C));
    double s = 0;
    for (float& v : p) s += v = static_cast<float>(std::exp(2.0 * rng.normal()));
    for (float& v : p) g.features.push_back(static_cast<float>(v / s));
  }
  g.current = 29;
  g.destination = 3;
  for (auto _ : state) benchmark::DoNotOptimize(net.predict(g).node_probs.data());
  models::set_num_threads(0);
  state.counters["nodes"] = net.config().new_nodes;
}

/// CGGN training throughput: Adam steps of 60 samples drawn from the bench building's room graph
/// and 4 more generated ones (sampling included, as `train predictor`); arg 0 = threads.
void bm_cggn_train(benchmark::State& state, Furniture furniture) {
  models::set_num_threads(static_cast<int>(state.range(0)));
  std::vector<engine::PredictorGraph> graphs;
  for (int seed = 0; seed < 5; ++seed) {
    const sim::Building b = sim::generate_building("train", seed, 0, *furniture);
    graphs.push_back(engine::predictor_graph(sim::RoomGraph(b.nav), b.id));
  }
  engine::PredictorTraining opt;
  opt.iterations = 1;
  const models::CggnConfig cfg = bench_predictor().config();
  for (auto _ : state) benchmark::DoNotOptimize(engine::train_predictor(graphs, {}, cfg, opt, nullptr).config().hidden);
  models::set_num_threads(0);
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(state.iterations() * opt.batch), benchmark::Counter::kIsRate);
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  keep_frame_buffers_in_heap();  // as `render` does
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::shared_ptr<const sim::Building> b;
  Furniture furniture;
  try {
    furniture = load_furniture_library();
    b = bench_building(furniture);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "toponav: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "bench building %s: %zu triangles, %d viewpoints\n", b->id.c_str(),
               b->mesh->num_triangles(), b->nav.size());
  // The default renderer (lit: room lights, sun, traced shadows, AO, textures), then the plain
  // Lambert mode, lit without shadow rays (the cost of shadows), and the primary-ray pass alone
  // (no shading) against raw packet queries over the same rays.
  benchmark::RegisterBenchmark("panorama_512x256/threads", bm_panorama, b, sim::RenderConfig{})
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("panorama_512x256_plain/threads", bm_panorama, b, shading(sim::Shading::kPlain))
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("panorama_512x256_lit_no_shadows/threads", bm_panorama, b,
                               shading(sim::Shading::kLit, false))
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("primary/renderer_ids_depth/threads", bm_panorama, b, shading(sim::Shading::kNone))
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("primary/raw_intersect16/threads", bm_raw_intersect16, b)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("renderer_build", bm_scene_build, b)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("gen/plan_and_geometry", bm_generate_geometry, furniture)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("gen/navigability", bm_navigability, furniture)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("gen/building_with_files", bm_generate_building, furniture)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("agent/step/G,P~,M", bm_agent_step, std::string("G,P~,M"), furniture)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("agent/step/G*,P*,M", bm_agent_step, std::string("G*,P*,M"), furniture)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("agent/step/G,P,M_learned_prerendered_1thread", bm_agent_step_learned, furniture)
      ->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("eval/oracle_G*,P*,M/threads", bm_eval_oracle, furniture)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  // Furniture instancing: Embree scene build and single-thread primary rays, instanced vs flat.
  benchmark::RegisterBenchmark("furniture/scene_build/flat", bm_furniture_scene_build, b)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("furniture/primary_512x256/flat", bm_furniture_primary, b)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("debugger/frame_1280x720_same_step", bm_debugger_frame, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("debugger/video_episode_h264_no_png", bm_debugger_video, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("debugger/videos_of_12_episodes_h264_no_png", bm_debugger_videos, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("debugger/time_to_first_frame", bm_debugger_first_frame, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/conv2d_3x3_16to32_8x64x128_fwd_bwd/threads", bm_conv2d_fwd_bwd)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/mlp_512_256_128_2_batch64_adam_step", bm_mlp_step)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/same_room_16_pairs_1thread", bm_same_room_scores)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/room_classifier_infer_512x256_1thread", bm_room_classifier_infer, b)
      ->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/views_5_candidates_1thread", bm_views_5_candidates, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/room_classifier_train_batch32/threads", bm_room_classifier_train)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/cggn_infer_30_rooms_1thread", bm_cggn_infer_30_rooms)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/cggn_train_step_batch60/threads", bm_cggn_train, furniture)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace toponav::app
