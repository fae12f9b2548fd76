// toponav bench: Google Benchmark timings of the renderer, generator, agent, debugger and
// models/ (flags such as --benchmark_filter pass through), registered by area in bench_world.cpp,
// bench_agent.cpp, bench_debugger.cpp and bench_models.cpp; --targets (bench_targets.cpp) runs
// those behind the issues' speed targets and prints each target beside its measured value. The building is TOPONAV_BENCH_BUILDING
// (a building directory) when set, else the first generated train building of seed 0.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <exception>
#include <string>
#include <vector>

#include "app/bench/bench_common.h"
#include "app/commands.h"
#include "app/debugger/episode_video.h"
#include "app/resources.h"
#include "core/error.h"
#include "core/output_path.h"

namespace toponav::app {

namespace fs = std::filesystem;

namespace {

bool one_of(const std::string& v, std::initializer_list<const char*> choices) {
  for (const char* c : choices)
    if (v == c) return true;
  return false;
}

bool number_in(const std::string& v, double lo, double hi, bool whole) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  return !v.empty() && end == v.c_str() + v.size() && std::isfinite(x) && x >= lo && x <= hi && (!whole || x == std::floor(x));
}

/// Why `arg` is not a flag `bench` takes ("" when it is): Google Benchmark 1.7's flags, each
/// value checked here, because the library aborts on a negative repetition count, prints its
/// usage and exits 0 on a bad choice, and reads "maybe" as true.
std::string flag_problem(const std::string& arg) {
  if (arg == "--help") return "";  // the library's usage
  if (arg.rfind("--benchmark_", 0) != 0 && arg.rfind("--v=", 0) != 0)
    return "not a flag of bench (--targets, and Google Benchmark's --benchmark_…=VALUE: see `toponav bench --help`)";
  const size_t eq = arg.find('=');
  const std::string name = arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
  const bool has_value = eq != std::string::npos;
  const std::string v = has_value ? arg.substr(eq + 1) : "";
  if (one_of(name, {"benchmark_list_tests", "benchmark_enable_random_interleaving", "benchmark_report_aggregates_only",
                    "benchmark_display_aggregates_only", "benchmark_counters_tabular"}))
    return !has_value || one_of(v, {"true", "false", "yes", "no", "on", "off", "1", "0"}) ? "" : "takes true or false";
  if (!has_value || v.empty()) return "needs a value (--" + name + "=VALUE)";
  if (name == "benchmark_filter" || name == "benchmark_out") return "";
  if (name == "benchmark_min_time") return number_in(v, 1e-9, 1e6, false) ? "" : "is not a number of seconds in (0, 1e6]";
  if (name == "benchmark_min_warmup_time") return number_in(v, 0, 1e6, false) ? "" : "is not a number of seconds in [0, 1e6]";
  if (name == "benchmark_repetitions") return number_in(v, 1, 1e6, true) ? "" : "is not a whole number in 1 .. 1000000";
  if (name == "benchmark_format") return one_of(v, {"console", "json", "csv"}) ? "" : "takes console, json or csv";
  if (name == "benchmark_out_format") return one_of(v, {"json", "console", "csv"}) ? "" : "takes json, console or csv";
  if (name == "benchmark_color")
    return one_of(v, {"auto", "true", "false", "yes", "no", "on", "off", "1", "0"}) ? "" : "takes auto, true or false";
  if (name == "benchmark_perf_counters") return "";  // the library checks the counter names
  if (name == "benchmark_time_unit") return one_of(v, {"ns", "us", "ms", "s"}) ? "" : "takes ns, us, ms or s";
  if (name == "benchmark_context") return v.find('=') != std::string::npos ? "" : "takes KEY=VALUE[,KEY=VALUE…]";
  if (name == "v") return number_in(v, 0, 100, true) ? "" : "is not a verbosity in 0 .. 100";
  return "not a flag of bench (see `toponav bench --help`)";
}

/// The flags' one-line refusal (exit 2), or the output file's (exit 1); 0 when all is well.
int check_flags(const std::vector<char*>& args) {
  std::string out, out_format = "json";
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string a = args[i];
    if (const std::string why = flag_problem(a); !why.empty()) {
      std::fprintf(stderr, "toponav: %s: %s\n", a.c_str(), why.c_str());
      return 2;
    }
    if (a.rfind("--benchmark_out=", 0) == 0) out = a.substr(16);
    if (a.rfind("--benchmark_out_format=", 0) == 0) out_format = a.substr(23);
  }
  if (out.empty()) return 0;
  try {
    // Google Benchmark writes the file itself: toponav's checks come first, so a user's file
    // is not replaced (only JSON is recognised as bench's own; a console or CSV report must
    // go to a new or empty file)
    toponav::check_output_file(out, toponav::OutputKind::kJson);
    std::error_code ec;
    if (out_format != "json" && fs::exists(out, ec) && fs::file_size(out, ec) > 0)
      throw toponav::Error(out, "exists; a " + out_format + " report goes to a new or empty file");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "toponav: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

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
  if (const int rc = check_flags(args); rc != 0) return rc;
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