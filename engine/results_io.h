#pragma once
/// @file
/// @brief The files of a results directory (DESIGN.md Conventions: Results directory):
/// results.json (R2R/REVERIE submission format), outcomes.json and metrics.json. Writers are
/// deterministic (sorted keys, doubles that round-trip exactly) and atomic (temp file, then
/// rename); readers throw sim::Error(file, problem) with a one-line problem.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/metrics.h"

namespace toponav::engine {

/// @brief One entry of a trajectory in results.json.
struct TrajectoryPoint {
  std::string viewpoint;   //!< image_id
  double heading = 0.0;    //!< radians (MatterSim convention)
  double elevation = 0.0;  //!< radians
};

/// @brief One results.json entry: `{"instr_id", "trajectory": [[viewpoint, heading, elevation],
/// ...], "predObjId"?}`.
struct ResultEntry {
  std::string instr_id;
  std::vector<TrajectoryPoint> trajectory;  //!< start first, every hop
  std::optional<int> pred_obj_id;           //!< written as "predObjId" when set
  bool object_goal = false;                 //!< an object-goal entry: "predObjId" always written (null when nothing was grounded)
};

/// @brief metrics.json in memory: the metrics and the implementation name of each agent slot.
struct MetricsFile {
  Metrics metrics;
  std::map<std::string, std::string> slots;  //!< slot letter/name → implementation name
};

/// @brief Writes results.json (a JSON array in the given order).
void save_results(const std::vector<ResultEntry>& results, const std::filesystem::path& file);
/// @brief The same for `count` entries held elsewhere: entry(i) is the i-th (no copy is made).
void save_results(size_t count, const std::function<const ResultEntry&(size_t)>& entry, const std::filesystem::path& file);
/// @throws sim::Error on a missing file, malformed JSON, a missing or mistyped field, an empty
/// trajectory or a duplicate instr_id.
std::vector<ResultEntry> load_results(const std::filesystem::path& file);

/// @brief Writes outcomes.json: the DESIGN.md keys plus oracle_success, nav_error, grounded,
/// shortest_to_stop_region, shortest_to_goal and (object goals) goal_object. Codes are one-letter
/// strings, "-" for none; infinite distances are written as null.
void save_outcomes(const std::vector<Outcome>& outcomes, const std::filesystem::path& file);
/// @brief Reads outcomes.json; the keys beyond DESIGN.md's are optional (defaults when absent).
/// @throws sim::Error on a missing file, malformed JSON, a missing or mistyped DESIGN.md field
/// or a duplicate instr_id.
std::vector<Outcome> load_outcomes(const std::filesystem::path& file);

/// @brief Writes metrics.json with `slots` (implementation per slot) under "slots".
void save_metrics(const Metrics& metrics, const std::map<std::string, std::string>& slots,
                  const std::filesystem::path& file);
/// @throws sim::Error on a missing file, malformed JSON or a missing or mistyped field.
MetricsFile load_metrics(const std::filesystem::path& file);

}  // namespace toponav::engine
