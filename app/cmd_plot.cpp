// toponav plot: SR and SPL of one or two results directories by goal room type, shortest-path
// length and floors the shortest path spans, and the failure tags — PNGs a person reads at a glance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <unordered_map>

#include "app/commands.h"
#include "app/debugger/results_session.h"
#include "core/atomic_file.h"
#include "core/output_path.h"
#include "engine/metrics.h"
#include "engine/results_io.h"
#include "engine/trace.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/region_codes.h"
#include "ui/image_output.h"
#include "ui/result_plots.h"
#include "ui/top_down_map.h"

namespace toponav::app {
namespace fs = std::filesystem;

namespace {

const char* const kLengthBins[] = {"< 5 m", "5-10 m", "10-15 m", "15-20 m", ">= 20 m"};

std::string length_bin(double metres) {
  if (!std::isfinite(metres)) return "";
  const int k = std::min(4, static_cast<int>(metres / 5.0));
  return kLengthBins[std::max(0, k)];
}

/// One run: its outcomes and, where its traces and buildings can be read, the floors each
/// entry's shortest path spans.
struct Run {
  std::string name;
  std::vector<engine::Outcome> outcomes;
  std::unordered_map<std::string, int> floors;  // instr_id → floors of the episode's shortest path
};

Run load_run(const fs::path& dir, const std::string& buildings_override) {
  Run run;
  run.name = toponav::without_trailing_slash(fs::absolute(dir).lexically_normal()).filename().string();
  run.outcomes = engine::load_outcomes(dir / "outcomes.json");
  std::map<fs::path, std::pair<std::unordered_map<std::string, int>, std::vector<int>>> levels;  // per building
  for (const engine::Outcome& o : run.outcomes) {
    const fs::path tf = dir / "traces" / trace_file_name(o.instr_id);
    if (!fs::exists(tf)) continue;
    const engine::Trace t = engine::load_entry_trace(tf, o.instr_id);
    const fs::path bdir = (buildings_override.empty() ? fs::path(t.buildings_root) : fs::path(buildings_override)) / t.building;
    auto it = levels.find(bdir);
    if (it == levels.end()) {
      std::pair<std::unordered_map<std::string, int>, std::vector<int>> entry;
      // a --buildings that lacks a trace's building is a mistake, not a reason to drop charts silently
      if (!buildings_override.empty() && !fs::exists(bdir / "connectivity.json"))
        throw sim::Error(bdir.string(), "not a building directory: --buildings " + buildings_override + " lacks building " +
                                            t.building + " of " + tf.string());
      if (fs::is_directory(bdir)) {
        const sim::Building b = sim::load_building(bdir, /*load_mesh=*/false);
        const ui::FloorLevels lv = ui::floor_levels(b);
        for (size_t i = 0; i < b.nav.viewpoints.size(); ++i) entry.first[b.nav.viewpoints[i].id] = static_cast<int>(i);
        entry.second = lv.viewpoint_level;
      }
      it = levels.emplace(bdir, std::move(entry)).first;
    }
    const auto& [index, level] = it->second;
    if (index.empty()) continue;
    std::set<int> seen;
    for (const std::string& v : t.episode.path)
      if (auto vi = index.find(v); vi != index.end()) seen.insert(level[static_cast<size_t>(vi->second)]);
    if (!seen.empty()) run.floors[o.instr_id] = static_cast<int>(seen.size());
  }
  return run;
}

/// SR or SPL (percent) per category; `key(run, outcome)` gives an outcome's category ("" = none).
template <class Key>
ui::BarSeries series_of(const Run& run, const std::vector<std::string>& categories, Key key, bool spl) {
  ui::BarSeries s;
  s.name = run.name;
  for (const std::string& c : categories) {
    double sum = 0;
    int n = 0;
    for (const engine::Outcome& o : run.outcomes) {
      if (key(run, o) != c) continue;
      sum += spl ? engine::spl_term(o.success, o.shortest_to_stop_region, o.path_length) : (o.success ? 1.0 : 0.0);
      ++n;
    }
    s.values.push_back(n ? 100.0 * sum / n : NAN);
    s.counts.push_back(n);
  }
  return s;
}

}  // namespace

const toponav::OutputLayout& plot_layout() {
  static const toponav::OutputLayout layout = [] {
    toponav::OutputLayout l;
    for (const char* name : {"sr_by_goal.png", "spl_by_goal.png", "sr_by_length.png", "spl_by_length.png",
                             "sr_by_floors.png", "spl_by_floors.png", "tags.png"})
      l.push_back(toponav::OutputEntry::file(name, toponav::OutputKind::kPng));
    return l;
  }();
  return layout;
}

int cmd_plot(const PlotArgs& a) {
  if (a.results.empty() || a.results.size() > 2) throw sim::Error("plot", "give --results once or twice (run A, run B)");
  if (a.results.size() == 2 && fs::weakly_canonical(a.results[0]) == fs::weakly_canonical(a.results[1]))
    throw sim::Error(a.results[1], "is given twice as --results (also as " + a.results[0] + "): a run against itself compares nothing");
  const fs::path out = toponav::check_output_folder(a.out, plot_layout(), a.force);
  std::vector<Run> runs;
  if (!a.buildings.empty() && !fs::is_directory(a.buildings)) throw sim::Error(a.buildings, "--buildings: not a folder of buildings");
  for (const std::string& r : a.results) runs.push_back(load_run(r, a.buildings));
  if (runs.size() == 2 && runs[0].name == runs[1].name) runs[0].name += " (A)", runs[1].name += " (B)";

  std::vector<std::string> written;
  toponav::StagingDir staging(out);
  auto chart = [&](const std::string& file, const std::string& title, const std::vector<std::string>& cats, auto key,
                   bool spl) {
    std::vector<ui::BarSeries> series;
    for (const Run& r : runs) series.push_back(series_of(r, cats, key, spl));
    ui::write_png_atomically(ui::draw_bar_chart(title, cats, series, spl ? "SPL (%)" : "SR (%)", 100.0).image,
                             staging.path() / file);
    written.push_back(file);
  };
  // goal room types present in any run, most frequent first
  std::map<char, int> goal_count;
  for (const Run& r : runs)
    for (const engine::Outcome& o : r.outcomes) ++goal_count[o.goal];
  std::vector<std::pair<int, char>> goals;
  for (const auto& [g, n] : goal_count) goals.push_back({-n, g});
  std::sort(goals.begin(), goals.end());
  std::vector<std::string> goal_names;
  for (const auto& [n, g] : goals) goal_names.push_back(g ? std::string(sim::region_code_name(g)) : "none");
  auto goal_key = [](const Run&, const engine::Outcome& o) { return o.goal ? std::string(sim::region_code_name(o.goal)) : std::string("none"); };
  chart("sr_by_goal.png", "Success rate by goal room type", goal_names, goal_key, false);
  chart("spl_by_goal.png", "SPL by goal room type", goal_names, goal_key, true);
  const std::vector<std::string> bins(std::begin(kLengthBins), std::end(kLengthBins));
  auto length_key = [](const Run&, const engine::Outcome& o) { return length_bin(o.shortest_to_goal); };
  chart("sr_by_length.png", "Success rate by shortest-path length (start to nearest goal viewpoint)", bins, length_key, false);
  chart("spl_by_length.png", "SPL by shortest-path length (start to nearest goal viewpoint)", bins, length_key, true);
  int max_floors = 0;
  for (const Run& r : runs)
    for (const auto& [id, f] : r.floors) max_floors = std::max(max_floors, f);
  if (max_floors > 0) {
    std::vector<std::string> floor_names;
    for (int f = 1; f <= max_floors; ++f) floor_names.push_back(std::to_string(f) + (f == 1 ? " floor" : " floors"));
    auto floor_key = [](const Run& r, const engine::Outcome& o) {  // each run's own traces
      auto it = r.floors.find(o.instr_id);
      return it == r.floors.end() ? std::string() : std::to_string(it->second) + (it->second == 1 ? " floor" : " floors");
    };
    chart("sr_by_floors.png", "Success rate by floors the shortest path spans", floor_names, floor_key, false);
    chart("spl_by_floors.png", "SPL by floors the shortest path spans", floor_names, floor_key, true);
  } else {
    std::fprintf(stderr, "plot: no trace's building was found (no traces, or the buildings moved: pass --buildings DIR): no charts by floors\n");
  }
  // failure tags: share of the entries carrying each tag
  std::vector<std::string> tags(engine::kFailureTags.begin(), engine::kFailureTags.end());
  std::vector<ui::BarSeries> series;
  double top = 0;
  for (const Run& r : runs) {
    ui::BarSeries s;
    s.name = r.name;
    for (const std::string& t : tags) {
      int n = 0;
      for (const engine::Outcome& o : r.outcomes) n += std::find(o.tags.begin(), o.tags.end(), t) != o.tags.end();
      s.values.push_back(r.outcomes.empty() ? NAN : 100.0 * n / static_cast<double>(r.outcomes.size()));
      s.counts.push_back(n);
      top = std::max(top, s.values.back());
    }
    series.push_back(std::move(s));
  }
  ui::write_png_atomically(ui::draw_bar_chart("Failure tags (% of entries; n = entries tagged)", tags, series,
                                              "entries (%)", std::max(10.0, std::ceil(top / 10.0) * 10.0))
                               .image,
                           staging.path() / "tags.png");
  written.push_back("tags.png");
  staging.commit();
  std::printf("plot: %zu charts in %s:", written.size(), out.c_str());
  for (const std::string& f : written) std::printf(" %s", f.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace toponav::app
