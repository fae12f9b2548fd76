// toponav bench --targets: runs the benchmarks behind every speed target an issue named and
// prints each target beside its measured value, one line each (medians when the run repeats).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/bench/bench_common.h"

namespace toponav::app {
namespace {

/// What one benchmark measured: its counters and its real time per iteration (ms).
struct Measured {
  std::map<std::string, double> counters;
  double ms = 0.0;
};
using Results = std::map<std::string, Measured>;

/// Keeps each benchmark's median (its only run when not repeated) and prints nothing itself.
class Capture : public benchmark::BenchmarkReporter {
 public:
  explicit Capture(Results& out) : out_(out) {}
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool aggregate = r.run_type == Run::RT_Aggregate;
      if (aggregate && r.aggregate_name != "median") continue;
      const std::string name = base_name(r.run_name.str());
      if (!aggregate && out_.count(name) && medians_.count(name)) continue;  // a median came already
      Measured m;
      m.ms = r.GetAdjustedRealTime() * to_ms(r.time_unit);
      for (const auto& [k, c] : r.counters) m.counters[k] = c.value;
      out_[name] = m;
      if (aggregate) medians_[name] = true;
      std::fprintf(stderr, "  measured %s\n", name.c_str());
    }
  }

 private:
  /// "a/threads/2/real_time" and "a/repeats:3" → "a/threads/2", "a"
  static std::string base_name(const std::string& full) {
    std::string out;
    size_t start = 0;
    while (start <= full.size()) {
      const size_t end = std::min(full.find('/', start), full.size());
      const std::string part = full.substr(start, end - start);
      if (part != "real_time" && part.find(':') == std::string::npos) out += (out.empty() ? "" : "/") + part;
      start = end + 1;
    }
    return out;
  }
  static double to_ms(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1e-6;
      case benchmark::kMicrosecond: return 1e-3;
      case benchmark::kMillisecond: return 1.0;
      default: return 1e3;
    }
  }
  Results& out_;
  std::map<std::string, bool> medians_;
};

struct Target {
  std::string what;    //!< what is measured, and where (threads, size)
  std::string issues;  //!< the issues that named it
  bool at_least;       //!< ≥ bound (else ≤ bound)
  double bound;        //!< NaN: the issue named the figure without a number
  std::string unit;
  std::function<std::optional<double>(const Results&)> value;
};

std::optional<double> counter(const Results& r, const std::string& bench, const std::string& key) {
  const auto it = r.find(bench);
  if (it == r.end() || !it->second.counters.count(key)) return std::nullopt;
  return it->second.counters.at(key);
}
std::optional<double> ms(const Results& r, const std::string& bench) {
  const auto it = r.find(bench);
  return it == r.end() ? std::nullopt : std::optional<double>(it->second.ms);
}

const double kNone = std::nan("");

std::vector<Target> targets() {
  const std::string pano = "panorama_512x256/threads/2", raw = "primary/raw_intersect16/threads/2";
  return {
      {"lit panorama 512x256, 2 threads", "4, 15", true, 80, "/s", [=](const Results& r) { return counter(r, pano, "panos/s"); }},
      {"lit panorama / raw rtcIntersect16 primary rate, 2 threads", "15", true, 0.55, "x",
       [=](const Results& r) -> std::optional<double> {
         const auto lit = counter(r, pano, "panos/s"), rays = counter(r, raw, "Mrays/s");
         if (!lit || !rays || *rays <= 0) return std::nullopt;
         return *lit / (*rays * 1e6 / (512.0 * 256.0));
       }},
      {"agent step compute, oracle G*,P*,M, 30-room building", "3", false, 5, "ms",
       [](const Results& r) { return ms(r, "agent/step/G*,P*,M"); }},
      {"agent step compute, learned G,P,M (pre-rendered), 1 thread", "13", false, 5, "ms",
       [](const Results& r) { return ms(r, "agent/step/G,P,M_learned_prerendered_1thread"); }},
      {"eval, oracle perception G*,P*,M, 2 threads", "3", true, 200, "episodes/s",
       [](const Results& r) { return counter(r, "eval/oracle_G*,P*,M/threads/2", "episodes/s"); }},
      {"eval, learned G,P,M with rendering, 2 threads", "13", true, 20, "episodes/s",
       [](const Results& r) { return counter(r, "eval/learned_G,P,M/threads/2", "episodes/s"); }},
      {"debugger frame 1280x720, all panels", "5", true, 30, "frames/s",
       [](const Results& r) { return counter(r, "debugger/frame_1280x720_same_step", "frames/s"); }},
      {"episode video 1280x720 H.264 end to end, no PNGs", "5, 15", true, 30, "frames/s",
       [](const Results& r) { return counter(r, "debugger/video_episode_h264_no_png", "frames/s"); }},
      {"time to first frame (render --trace --step 0)", "5", false, kNone, "ms",
       [](const Results& r) { return ms(r, "debugger/time_to_first_frame"); }},
      {"room classifier inference 512x256, 1 thread", "6", false, kNone, "ms",
       [](const Results& r) { return ms(r, "models/room_classifier_infer_512x256_1thread"); }},
      {"same-room classifier, per pair, 1 thread", "6", false, kNone, "ms",
       [](const Results& r) -> std::optional<double> {
         const auto t = ms(r, "models/same_room_16_pairs_1thread");
         return t ? std::optional<double>(*t / 16.0) : std::nullopt;
       }},
      {"room classifier training, 2 threads", "6", true, kNone, "images/s",
       [](const Results& r) { return counter(r, "models/room_classifier_train_batch32/threads/2", "images/s"); }},
      {"CGGN inference, 30 observed rooms, B = 5, 1 thread", "12", false, 2, "ms",
       [](const Results& r) { return ms(r, "models/cggn_infer_30_rooms_1thread"); }},
      {"CGGN training, 2 threads", "12", true, kNone, "samples/s",
       [](const Results& r) { return counter(r, "models/cggn_train_step_batch60/threads/2", "samples/s"); }},
  };
}

std::string format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::fabs(v) >= 100 ? "%.0f" : std::fabs(v) >= 10 ? "%.1f" : "%.3g", v);
  return buf;
}

}  // namespace

std::string targets_filter() {
  return "^(panorama_512x256/threads/2|primary/raw_intersect16/threads/2|agent/step/G\\*,P\\*,M|"
         "agent/step/G,P,M_learned_prerendered_1thread|eval/oracle_G\\*,P\\*,M/threads/2|eval/learned_G,P,M/threads/2|"
         "debugger/frame_1280x720_same_step|debugger/video_episode_h264_no_png|debugger/time_to_first_frame|"
         "models/room_classifier_infer_512x256_1thread|models/same_room_16_pairs_1thread|"
         "models/room_classifier_train_batch32/threads/2|models/cggn_infer_30_rooms_1thread|"
         "models/cggn_train_step_batch60/threads/2)(/real_time)?$";
}

int run_targets() {
  Results results;
  Capture capture(results);
  benchmark::RunSpecifiedBenchmarks(&capture);
  int missed = 0, unmeasured = 0;
  std::printf("%-60s %-6s %-20s %-20s %s\n", "target", "issue", "bound", "measured", "");
  for (const Target& t : targets()) {
    const std::optional<double> v = t.value(results);
    const bool numbered = !std::isnan(t.bound);
    const std::string bound = numbered ? std::string(t.at_least ? ">= " : "<= ") + format(t.bound) + " " + t.unit : "(no number)";
    std::string verdict = "-";
    if (!v) {
      verdict = "not measured";
      ++unmeasured;
    } else if (numbered) {
      const bool met = t.at_least ? *v >= t.bound : *v <= t.bound;
      verdict = met ? "met" : "MISSED";
      missed += !met;
    }
    std::printf("%-60s %-6s %-20s %-20s %s\n", t.what.c_str(), t.issues.c_str(), bound.c_str(),
                v ? (format(*v) + " " + t.unit).c_str() : "-", verdict.c_str());
  }
  std::printf("%-60s %-6s %-20s %-20s %s\n", "whole shipped training (scripts/train-all.sh)", "13", "<= 20 min",
              "-", "not run by bench: time scripts/train-all.sh (docs/benchmarks.md)");
  std::printf("%d of the numbered targets missed%s\n", missed,
              unmeasured ? (", " + std::to_string(unmeasured) + " not measured (a --benchmark_filter left them out?)").c_str() : "");
  return 0;
}

}  // namespace toponav::app
