#pragma once
/// @file
/// @brief An eval results directory opened for browsing: its outcomes and metrics (the episode
/// browser's list) and the trace of the episode picked, loaded on demand.
#include <filesystem>
#include <memory>
#include <string>

#include "engine/eval_run.h"
#include "engine/trace.h"
#include "sim/building.h"
#include "ui/episode_view.h"

namespace toponav::app {

using engine::trace_file_name;  // eval's trace file name of an instr_id (engine/eval_run.h)

class ResultsSession {
 public:
  /// @brief `compare_dir` (optional) is a second run's results directory: the list then puts the
  /// episodes whose outcome flips between the runs first (engine::diff_outcomes, as `toponav
  /// diff`), carries B's outcomes, and open() also loads B's trace of the episode.
  /// @throws sim::Error on a missing or malformed outcomes.json / metrics.json
  /// `textures` resolves the buildings' furniture textures (nullptr: drawn without them).
  ResultsSession(const std::filesystem::path& dir, std::string buildings_override = "",
                 const std::filesystem::path& compare_dir = {}, std::shared_ptr<sim::TextureStore> textures = nullptr);

  const ui::EpisodeList& list() const { return list_; }
  /// @brief Loads episode `i` (index into list().outcomes) and its building (cached by id).
  /// @throws sim::Error when its trace is missing or malformed
  void open(int i);
  int current() const { return current_; }
  const engine::Trace& trace() const { return trace_; }
  const engine::Outcome* outcome() const { return current_ < 0 ? nullptr : &list_.outcomes[static_cast<size_t>(current_)]; }
  std::shared_ptr<const sim::Building> building() const { return building_; }
  /// @brief Run B's trace and outcome of the current episode; null without a comparison or when
  /// B has no such episode.
  const engine::Trace* trace_b() const { return has_b_ ? &trace_b_ : nullptr; }
  const engine::Outcome* outcome_b() const;
  bool comparing() const { return !compare_dir_.empty(); }
  /// @brief "A: <dir name> (<spec>)" / "B: ..." for the views' labels.
  std::string label_a() const;
  std::string label_b() const;

 private:
  std::filesystem::path dir_;
  std::string buildings_;
  std::shared_ptr<sim::TextureStore> textures_;
  ui::EpisodeList list_;
  int current_ = -1;
  engine::Trace trace_;
  std::string building_key_;
  std::shared_ptr<const sim::Building> building_;
  std::filesystem::path compare_dir_;
  engine::Trace trace_b_;
  bool has_b_ = false;
};

}  // namespace toponav::app
