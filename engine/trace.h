#pragma once
/// @file
/// @brief Trace files: one episode's StepRecords plus what a replay needs to re-render it (the
/// buildings root, building id, renderer settings). Panoramas are not stored: rendering is
/// deterministic, so a replay renders them again (DESIGN.md Conventions: Traces).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/agent.h"
#include "engine/episode.h"
#include "engine/step_record.h"

namespace toponav::engine {

inline constexpr int kTraceVersion = 1;

struct Trace {
  std::string buildings_root;     //!< absolute path; `--buildings DIR` replaces it on replay
  std::string building;           //!< building id: the building is <root>/<building>/
  std::string instr_id;
  std::string instruction;
  Episode episode;
  std::string agent;              //!< spec, e.g. "G,P*,M"
  std::map<std::string, std::string> slots;  //!< implementation per slot
  int max_steps = 15;
  int top_k = 3;
  double view_evidence = 0.0;  //!< AgentConfig::view_evidence (0 in traces before it)
  uint64_t seed = 0;
  int pano_width = 512, pano_height = 256;   //!< renderer settings of the panorama reference
  std::vector<StepRecord> steps;
  std::vector<std::string> trajectory;       //!< viewpoint ids, start first
  bool stopped = false;
  std::optional<int> grounded_object;
  /// Hindsight (engine/hindsight.h): % of room entries whose type the step before's first
  /// imagined node named; none without G or without a room entry.
  std::optional<double> prediction_next_room_accuracy;
};

/// @brief The buildings root as a trace records it: absolute, lexically normal, no trailing slash.
std::string trace_buildings_root(const std::filesystem::path& buildings_root);
/// @brief The one builder of a trace's header (everything but the steps and the result) for
/// instruction `instruction` of `episode`, run by an agent with `config` whose slots are `slots`
/// (AgentModules::slot_names). `buildings_root` is made absolute and normal.
Trace trace_header(const std::filesystem::path& buildings_root, const Episode& episode, size_t instruction,
                   const AgentConfig& config, std::map<std::string, std::string> slots);
/// @brief Fills the result fields of `t` (trajectory ids, stopped, grounded object) from a finished
/// agent, and the hindsight accuracy from t.steps.
void record_result(Trace& t, const Agent& agent);

/// @brief Writes a trace (JSON; probabilities rounded to 5 significant digits) atomically.
void save_trace(const Trace& t, const std::filesystem::path& file);
/// @brief The JSON text save_trace writes.
std::string trace_json(const Trace& t);
/// @throws sim::Error naming the file and problem (malformed JSON, wrong format or version,
/// missing fields)
Trace load_trace(const std::filesystem::path& file);

/// @brief The trace of entry `instr_id` of an eval run, from `file` (its traces/ file): load_trace,
/// and the trace must be that entry's (a trace copied over another entry's file is refused).
/// @throws sim::Error naming the file
Trace load_entry_trace(const std::filesystem::path& file, const std::string& instr_id);

/// @brief Checks that `t` is a trace of `b`: its building id, and every viewpoint it names (the
/// trajectory, each step's viewpoint and its index, the candidates, the new cameras) are `b`'s.
/// A trace edited, or mixed up with another building's, would otherwise draw that building's
/// panoramas and map under its own labels.
/// @throws sim::Error "<where>: …" naming the first viewpoint that is not the building's
void check_trace_of(const Trace& t, const sim::Building& b, const std::string& where);

/// @brief Rounds to 5 significant digits, the precision traces keep.
double trace_round(double x);

}  // namespace toponav::engine
