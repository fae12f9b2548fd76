// toponav eval-mapping: the room level of eval runs against the buildings (engine/mapping_metrics.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/atomic_file.h"
#include "core/output_path.h"
#include "engine/episode.h"
#include "engine/mapping_metrics.h"
#include "engine/results_io.h"
#include "engine/trace.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/json_file.h"

namespace toponav::app {
namespace fs = std::filesystem;

int cmd_eval_mapping(const EvalMappingArgs& a) {
  toponav::refuse_same_output({{"--out", a.out}, {"--append-md", a.append_md}});
  toponav::check_output_file(a.out, toponav::OutputKind::kJson);
  if (!a.append_md.empty()) toponav::check_output_file(a.append_md, toponav::OutputKind::kMarkdown);
  nlohmann::json runs = nlohmann::json::array();
  std::string md = "\n| run | perception | episodes | rooms created | rooms visited | purity % | completeness % | fused room type % (rooms) | fused type % (cameras) | camera type % (no room fusion) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < a.results.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (fs::weakly_canonical(a.results[i]) == fs::weakly_canonical(a.results[j]))
        throw sim::Error(a.results[i], "is given twice as --results (also as " + a.results[j] + ")");
  for (const std::string& dir : a.results) {
    const fs::path traces = fs::path(dir) / "traces";
    if (!fs::is_directory(traces)) throw sim::Error(dir, "not an eval results directory (no traces/)");
    std::vector<fs::path> files;
    std::vector<std::string> ids;  // the entry each file must be the trace of ("" = any, no outcomes.json)
    // a folder with run.json is an eval run: its outcomes.json says which traces to score (and a
    // stopped run's absence of one says so, rather than its finished traces being scored)
    if (fs::exists(fs::path(dir) / "outcomes.json") || fs::exists(fs::path(dir) / "run.json")) {
      // every entry the run scored, in its order: a missing trace is an error, not a smaller score
      for (const engine::Outcome& o : engine::load_outcomes(fs::path(dir) / "outcomes.json")) {
        files.push_back(traces / engine::trace_file_name(o.instr_id));
        ids.push_back(o.instr_id);
        if (!fs::exists(files.back()))
          throw sim::Error(files.back().string(), "missing: outcomes.json lists entry " + o.instr_id);
      }
    } else {
      for (const auto& e : fs::directory_iterator(traces))
        if (e.path().extension() == ".json") files.push_back(e.path());
      std::sort(files.begin(), files.end());
    }
    if (files.empty()) throw sim::Error(traces.string(), "no traces");
    std::map<std::string, sim::NavGraph> navs;
    engine::MappingTally tally;
    std::string perception, agent;
    for (size_t k = 0; k < files.size(); ++k) {
      const fs::path& f = files[k];
      const engine::Trace t = k < ids.size() ? engine::load_entry_trace(f, ids[k]) : engine::load_trace(f);
      if (t.steps.empty()) continue;
      const fs::path root = a.buildings.empty() ? fs::path(t.buildings_root) : fs::path(a.buildings);
      auto it = navs.find(t.building);
      if (it == navs.end()) it = navs.emplace(t.building, sim::load_nav_graph(root / t.building, t.building)).first;
      tally.add(t.steps.back().graph, it->second);
      if (auto s = t.slots.find("perception"); s != t.slots.end()) perception = s->second;
      agent = t.agent;
    }
    const engine::MappingMetrics m = tally.result();
    nlohmann::json j;
    j["results"] = dir;
    j["agent"] = agent;
    j["perception"] = perception;
    j["episodes"] = m.episodes;
    j["rooms_created"] = m.rooms_created;
    j["rooms_visited"] = m.rooms_visited;
    j["purity"] = m.purity;
    j["completeness"] = m.completeness;
    j["room_type_accuracy"] = m.room_type_accuracy;
    j["fused_camera_accuracy"] = m.fused_camera_accuracy;
    j["camera_accuracy"] = m.camera_accuracy;
    runs.push_back(j);
    char buf[512];
    std::snprintf(buf, sizeof buf, "| %s | %s | %d | %.2f | %.2f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", agent.c_str(),
                  perception.c_str(), m.episodes, m.rooms_created, m.rooms_visited, m.purity, m.completeness,
                  m.room_type_accuracy, m.fused_camera_accuracy, m.camera_accuracy);
    md += buf;
    std::printf("%s", buf);
  }
  sim::write_json_atomically(a.out, nlohmann::json{{"runs", runs}}, 2);
  if (!a.append_md.empty()) toponav::append_file_atomically(a.append_md, md + "\nCommand: `" + a.command_line + "`\n");
  return 0;
}

}  // namespace toponav::app
