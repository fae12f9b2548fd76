// toponav bench: Google Benchmark timings of the renderer, generator, agent, debugger and
// models/ (flags such as --benchmark_filter pass through), registered by area in bench_world.cpp,
// bench_agent.cpp, bench_debugger.cpp and bench_models.cpp. The building is TOPONAV_BENCH_BUILDING
// (a building directory) when set, else the first generated train building of seed 0.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <exception>

#include "app/bench/bench_common.h"
#include "app/commands.h"
#include "app/debugger/episode_video.h"
#include "app/resources.h"

namespace toponav::app {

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
  register_world_benchmarks(b, furniture);
  register_agent_benchmarks(furniture);
  register_debugger_benchmarks(b);
  register_model_benchmarks(b, furniture);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace toponav::app