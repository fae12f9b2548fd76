#include "app/debugger/results_session.h"

#include "app/debugger/step_images.h"
#include "engine/outcome_diff.h"
#include "engine/results_io.h"

namespace toponav::app {

ResultsSession::ResultsSession(const std::filesystem::path& dir, std::string buildings_override,
                               const std::filesystem::path& compare_dir, std::shared_ptr<sim::TextureStore> textures)
    : dir_(dir), buildings_(std::move(buildings_override)), textures_(std::move(textures)), compare_dir_(compare_dir) {
  list_.outcomes = engine::load_outcomes(dir / "outcomes.json");
  list_.metrics = engine::load_metrics(dir / "metrics.json").metrics;
  if (compare_dir_.empty()) return;
  engine::check_comparable_runs(dir, compare_dir_);
  const std::vector<engine::Outcome> b = engine::load_outcomes(compare_dir_ / "outcomes.json");
  list_.metrics_b = engine::load_metrics(compare_dir_ / "metrics.json").metrics;
  const std::vector<engine::OutcomeDiffEntry> diff = engine::diff_outcomes(list_.outcomes, b);
  for (const engine::OutcomeDiffEntry& e : diff) {
    if (e.change == engine::OutcomeChange::kFlip) list_.first.push_back(e.instr_id);
    if (e.a && e.b) list_.compare[e.instr_id] = *e.b;
  }
  if (!list_.compare.empty()) list_.paired = engine::paired_sr_difference(diff);
}

const engine::Outcome* ResultsSession::outcome_b() const {
  if (!has_b_) return nullptr;
  const auto it = list_.compare.find(trace_b_.instr_id);
  return it == list_.compare.end() ? nullptr : &it->second;
}

namespace {

std::string run_label(const char* letter, const std::filesystem::path& dir, const engine::Trace* t) {
  std::string name = dir.lexically_normal().filename().string();
  if (name.empty()) name = dir.lexically_normal().parent_path().filename().string();
  return std::string(letter) + ": " + name + (t && !t->agent.empty() ? " (" + t->agent + ")" : "");
}

}  // namespace

std::string ResultsSession::label_a() const { return run_label("A", dir_, current_ < 0 ? nullptr : &trace_); }
std::string ResultsSession::label_b() const { return run_label("B", compare_dir_, trace_b()); }

void ResultsSession::open(int i) {
  engine::Trace t = engine::load_trace(dir_ / "traces" / trace_file_name(list_.outcomes.at(static_cast<size_t>(i)).instr_id));
  const std::string key = (buildings_.empty() ? t.buildings_root : buildings_) + "/" + t.building;
  if (key != building_key_) {
    building_ = load_trace_building(t, buildings_, textures_);
    building_key_ = key;
  }
  trace_ = std::move(t);
  current_ = i;
  has_b_ = false;
  if (comparing() && list_.compare.count(trace_.instr_id)) {
    trace_b_ = engine::load_trace(compare_dir_ / "traces" / trace_file_name(trace_.instr_id));
    has_b_ = !trace_b_.steps.empty();
  }
}

}  // namespace toponav::app
