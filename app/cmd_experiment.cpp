// toponav experiment ablation: the paper's ablation table in one command — every row an eval of
// the same episodes (DIR/runs/<row>/, a results folder each), DIR/table.json and table.md with the
// DESIGN metrics of every row, and each row's stop-location confusion (goal type down, type of the
// region stopped in across) in DIR/stop_confusion/<row>.png. The navigator is the heuristic one
// (docs/engine.md) until a learned navigator ships; table.json names every row's slots.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "app/commands.h"
#include "app/learned_models.h"
#include "app/resources.h"
#include "core/atomic_file.h"
#include "core/output_path.h"
#include "engine/evaluation.h"
#include "sim/error.h"
#include "sim/json_file.h"
#include "ui/image_output.h"
#include "ui/perception_plots.h"

namespace toponav::app {
namespace fs = std::filesystem;

const std::vector<std::string>& ablation_rows() {
  static const std::vector<std::string> rows = {"baseline", "baseline@50", "G",     "G,P",      "G,M",      "G,P,M",
                                                "G,P,M@50", "G*",          "G,P*",  "G,P*@50", "G,P*,M", "G,P*,M@50"};
  return rows;
}

namespace {

/// A row's folder name: ',' → '_', '*' → 'S', '~' → 'N', '@' → '_at' ("G,P*,M@50" → "G_PS_M_at50").
std::string row_folder(const std::string& row) {
  std::string s;
  for (char c : row) {
    if (c == ',') s += '_';
    else if (c == '*') s += 'S';
    else if (c == '~') s += 'N';
    else if (c == '@') s += "_at";
    else s += c;
  }
  return s;
}

cv::Mat stop_confusion_image(const engine::Metrics& m, const std::string& title) {
  std::set<char> codes;
  for (const auto& [goal, row] : m.stop_confusion) {
    codes.insert(goal);
    for (const auto& [stop, n] : row) codes.insert(stop);
  }
  const std::string order(codes.begin(), codes.end());
  std::vector<std::vector<int>> c(order.size(), std::vector<int>(order.size(), 0));
  for (const auto& [goal, row] : m.stop_confusion)
    for (const auto& [stop, n] : row) c[order.find(goal)][order.find(stop)] = n;
  return ui::draw_confusion_matrix(order, c, title, "region type where the episode ended ->", "rows: goal type ('-': none)");
}

}  // namespace

int cmd_experiment(const ExperimentArgs& a) {
  if (a.what == "area-goal-rooms") return experiment_area_goal_rooms(a);
  if (a.what != "ablation") throw sim::Error("experiment", "unknown experiment '" + a.what + "' (ablation, area-goal-rooms)");
  if (a.buildings.empty() || a.episodes.empty()) throw sim::Error("experiment ablation", "--buildings and --episodes are required");
  using toponav::OutputEntry;
  static const toponav::OutputLayout layout{
      {"table.json"}, {"table.md"},
      OutputEntry::folder_of("runs", {OutputEntry::folder_of("*", engine::results_dir_layout())}),  // one eval run per row
      OutputEntry::folder_of("stop_confusion", {OutputEntry::file("*.png", toponav::OutputKind::kPng)})};
  const fs::path out = toponav::check_output_folder(a.out, layout, a.force);
  toponav::StagingDir staging(out);
  fs::create_directories(staging.path() / "runs");
  fs::create_directories(staging.path() / "stop_confusion");
  nlohmann::json rows = nlohmann::json::object(), slots = nlohmann::json::object();
  std::ostringstream md;
  md << "| row | episodes | SR | OSR | SPL | RGS | RGSPL | wrong-room stop (% of failures) |\n|---|---|---|---|---|---|---|---|\n";
  for (const std::string& row : ablation_rows()) {
    const size_t at = row.find('@');
    engine::EvalConfig cfg;
    cfg.textures = furniture_textures();
    cfg.buildings = a.buildings;
    cfg.episodes = a.episodes;
    cfg.agent.spec = engine::AgentSpec::parse(row.substr(0, at));
    cfg.agent.max_steps = at == std::string::npos ? 15 : std::stoi(row.substr(at + 1));
    cfg.agent.seed = a.seed;
    cfg.threads = a.threads;
    cfg.out = staging.path() / "runs" / row_folder(row);
    cfg.predictor = predictor_for(cfg.agent.spec, a.predictor);
    cfg.learned = learned_perception_for(cfg.agent.spec);
    cfg.navigator = navigator_for(cfg.agent.spec, a.navigator);
    const engine::EvalSummary s = engine::run_eval(cfg);
    const engine::Metrics& m = s.metrics;
    rows[row] = {{"episodes", m.episodes}, {"sr", m.sr},       {"osr", m.osr},
                 {"spl", m.spl},           {"rgs", m.rgs},     {"rgspl", m.rgspl},
                 {"wrong_room_stop_rate", m.wrong_room_stop_rate}, {"max_steps", cfg.agent.max_steps},
                 {"results", "runs/" + row_folder(row)}};
    slots[row] = s.slots;
    char line[256];
    std::snprintf(line, sizeof line, "| `%s` | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", row.c_str(), m.episodes, m.sr, m.osr,
                  m.spl, m.rgs, m.rgspl, m.wrong_room_stop_rate);
    md << line;
    ui::write_png_atomically(stop_confusion_image(m, "stop location, " + row + " (" + std::to_string(m.episodes) + " entries)"),
                             staging.path() / "stop_confusion" / (row_folder(row) + ".png"));
    if (!a.quiet) std::fprintf(stderr, "experiment ablation: %-10s SR %5.1f  SPL %5.1f  (%d entries, %.1f s)\n", row.c_str(), m.sr, m.spl,
                               m.episodes, s.seconds);
  }
  nlohmann::json j = {{"experiment", "ablation"}, {"buildings", fs::absolute(a.buildings).string()},
                      {"episodes", fs::absolute(a.episodes).string()}, {"seed", a.seed},
                      {"rows", rows}, {"order", ablation_rows()}, {"slots", slots},
                      {"note", "max_steps 15 unless the row ends in @50; navigation: the heuristic navigator (docs/engine.md)"}};
  sim::write_json_atomically(staging.path() / "table.json", j);
  {
    std::ofstream f(staging.path() / "table.md");
    f << "# Ablation (`toponav experiment ablation`, seed " << a.seed << ")\n\n" << md.str()
      << "\nRows: G subgoal from the predictor, P the STOP rule, M the map rule; `*` an oracle; `@50` 50 steps, else 15.\n";
    if (!f) throw sim::Error((staging.path() / "table.md").string(), "cannot write");
  }
  staging.commit();
  std::printf("%s", md.str().c_str());
  return 0;
}

}  // namespace toponav::app
