#include "app/results_session.h"

#include "app/step_images.h"
#include "engine/results_io.h"

namespace toponav::app {

std::string trace_file_name(const std::string& instr_id) {
  std::string s = instr_id;
  for (char& c : s)
    if (c == '/' || c == '\\') c = '_';
  return s + ".json";
}

ResultsSession::ResultsSession(const std::filesystem::path& dir, std::string buildings_override)
    : dir_(dir), buildings_(std::move(buildings_override)) {
  list_.outcomes = engine::load_outcomes(dir / "outcomes.json");
  list_.metrics = engine::load_metrics(dir / "metrics.json").metrics;
}

void ResultsSession::open(int i) {
  engine::Trace t = engine::load_trace(dir_ / "traces" / trace_file_name(list_.outcomes.at(static_cast<size_t>(i)).instr_id));
  const std::string key = (buildings_.empty() ? t.buildings_root : buildings_) + "/" + t.building;
  if (key != building_key_) {
    building_ = load_trace_building(t, buildings_);
    building_key_ = key;
  }
  trace_ = std::move(t);
  current_ = i;
}

}  // namespace toponav::app
