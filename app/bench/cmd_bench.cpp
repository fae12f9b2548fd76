// toponav bench: Google Benchmark timings of the renderer, generator, agent, debugger and
// models/ (flags such as --benchmark_filter pass through), registered by area in bench_world.cpp,
// bench_agent.cpp, bench_debugger.cpp and bench_models.cpp; --targets (bench_targets.cpp) runs
// those behind the issues' speed targets and prints each target beside its measured value. The building is TOPONAV_BENCH_BUILDING
// (a building directory) when set, else the first generated train building of seed 0.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "app/bench/bench_common.h"
#include "app/commands.h"
#include "app/debugger/episode_video.h"
#include "app/resources.h"

namespace toponav::app {

int cmd_bench(int argc, char** argv) {
  // --targets: only the benchmarks behind the issues' targets, then one line per target
  bool targets = false, filtered = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--targets") {
      targets = true;
      continue;
    }
    filtered |= std::string(argv[i]).rfind("--benchmark_filter", 0) == 0;
    args.push_back(argv[i]);
  }
  std::string filter = "--benchmark_filter=" + targets_filter();
  if (targets && !filtered) args.push_back(filter.data());
  argc = static_cast<int>(args.size());
  args.push_back(nullptr);
  argv = args.data();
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
  const int rc = targets ? run_targets() : (benchmark::RunSpecifiedBenchmarks(), 0);
  benchmark::Shutdown();
  return rc;
}

}  // namespace toponav::app