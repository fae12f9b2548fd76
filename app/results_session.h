#pragma once
/// @file
/// @brief An eval results directory opened for browsing: its outcomes and metrics (the episode
/// browser's list) and the trace of the episode picked, loaded on demand.
#include <filesystem>
#include <memory>
#include <string>

#include "engine/trace.h"
#include "sim/building.h"
#include "ui/episode_view.h"

namespace toponav::app {

/// @brief eval's trace file name for an instr_id (path separators replaced, ".json").
std::string trace_file_name(const std::string& instr_id);

class ResultsSession {
 public:
  /// @throws sim::Error on a missing or malformed outcomes.json / metrics.json
  ResultsSession(const std::filesystem::path& dir, std::string buildings_override = "");

  const ui::EpisodeList& list() const { return list_; }
  /// @brief Loads episode `i` (index into list().outcomes) and its building (cached by id).
  /// @throws sim::Error when its trace is missing or malformed
  void open(int i);
  int current() const { return current_; }
  const engine::Trace& trace() const { return trace_; }
  const engine::Outcome* outcome() const { return current_ < 0 ? nullptr : &list_.outcomes[static_cast<size_t>(current_)]; }
  std::shared_ptr<const sim::Building> building() const { return building_; }

 private:
  std::filesystem::path dir_;
  std::string buildings_;
  ui::EpisodeList list_;
  int current_ = -1;
  engine::Trace trace_;
  std::string building_key_;
  std::shared_ptr<const sim::Building> building_;
};

}  // namespace toponav::app
