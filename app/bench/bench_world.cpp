// toponav bench: the world — panorama rendering, Embree queries, building generation and
// furniture instancing.
#include <benchmark/benchmark.h>
#include <unistd.h>
#include <xmmintrin.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "app/bench/bench_common.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/navigability.h"
#include "sim/procgen/generator.h"
#include "sim/procgen/geometry_builder.h"
#include "sim/ray_scene.h"
#include "sim/render/panorama_renderer.h"

namespace toponav::app {
std::shared_ptr<const sim::Building> bench_building(const Furniture& furniture) {
  if (const char* dir = std::getenv("TOPONAV_BENCH_BUILDING"); dir && *dir) {
    auto b = std::make_shared<sim::Building>(sim::load_building(dir, true, furniture->textures()));
    if (!b->has_geometry()) throw sim::Error(dir, "no mesh: graph-only building");
    return b;
  }
  return std::make_shared<sim::Building>(sim::generate_building("train", 0, 0, *furniture));
}

namespace {

constexpr int kWidth = 512, kHeight = 256;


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

}  // namespace

void register_world_benchmarks(std::shared_ptr<const sim::Building> b, Furniture furniture) {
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
  // Furniture instancing: Embree scene build and single-thread primary rays, instanced vs flat.
  benchmark::RegisterBenchmark("furniture/scene_build/flat", bm_furniture_scene_build, b)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("furniture/primary_512x256/flat", bm_furniture_primary, b)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
}

}  // namespace toponav::app
