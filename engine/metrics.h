#pragma once
/// @file
/// @brief Outcome of one episode and the aggregate metrics (DESIGN.md Conventions: Metrics,
/// Results directory). Everything is computed from the trajectory and the building's graph.
/// Exact definitions, including the choices DESIGN.md leaves open: docs/metrics.md.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/episode.h"
#include "sim/building.h"

namespace toponav::engine {

/// @brief What an agent did in one episode (one instruction).
struct EpisodeRun {
  std::string instr_id;
  std::vector<int> trajectory;   //!< viewpoint indices, start first, every hop (backtracks too)
  bool stopped = false;          //!< chose STOP (else ran out of steps)
  std::optional<int> pred_obj_id;  //!< grounded object (object goals)
};

/// @brief outcomes.json entry (DESIGN.md).
struct Outcome {
  std::string instr_id;
  bool success = false;
  bool oracle_success = false;   //!< some trajectory viewpoint was a success location (OSR)
  bool stopped = false;
  std::string stop_viewpoint;
  int stop_region = -1;
  char stop_type = 0;            //!< 0 when the final viewpoint is in no region
  char goal = 0;                 //!< goal room type
  std::optional<int> goal_object;
  int steps = 0;                 //!< hops taken
  double path_length = 0.0;      //!< m
  double shortest_to_stop_region = 0.0;  //!< ℓ of `spl`, m
  double shortest_to_goal = 0.0;         //!< ℓ of `spl_nearest`, m
  double nav_error = 0.0;        //!< m
  /// Object goals: success and the grounded object is the target. Room goals have nothing to
  /// ground, so there it equals `success` (RGS = SR on room-goal runs).
  bool grounded = false;
  std::vector<std::string> tags;  //!< in the order of kFailureTags
};

/// @brief The failure tags of DESIGN.md, in the order an Outcome lists them.
inline const std::vector<std::string> kFailureTags = {
    "wrong_room_stop", "timeout", "right_type_wrong_room", "missed_goal", "missed_object", "loop"};

/// @brief Object goals succeed when ending within this distance (Euclidean between viewpoint
/// positions) of a viewpoint that sees the target (REVERIE's 3 m).
inline constexpr double kObjectSuccessRadius = 3.0;  //!< m

/// @brief Per-building tables the scoring needs, computed once: geodesic distances to every
/// region, every room type and every object's success locations. Immutable after construction,
/// so one context serves all episodes of its building on any number of threads. Keeps a
/// reference to the building, which must outlive it.
class ScoringContext {
 public:
  /// @brief Computes object visibility with sim::visible_objects (none without a mesh).
  explicit ScoringContext(const sim::Building& b);
  /// @brief Reuses a visibility table already computed (per viewpoint, sorted object ids).
  ScoringContext(const sim::Building& b, const std::vector<std::vector<int>>& visible);

  const sim::Building& building() const { return *building_; }
  /// @brief Geodesic distance (m) of every viewpoint to the nearest viewpoint of region
  /// `region_index`; all kUnreachable for an unknown region.
  const std::vector<double>& to_region(int region_index) const;
  /// @brief Geodesic distance (m) of every viewpoint to the nearest viewpoint of type `code`.
  const std::vector<double>& to_type(char code) const;
  /// @brief Geodesic distance (m) of every viewpoint to the nearest success location of object
  /// `object_id`.
  const std::vector<double>& to_object(int object_id) const;
  /// @brief Per viewpoint, 1 when ending there succeeds for object `object_id` (included and
  /// within kObjectSuccessRadius of a viewpoint that sees it); all 0 for an unknown object.
  const std::vector<uint8_t>& object_success(int object_id) const;

 private:
  const sim::Building* building_;
  std::map<int, std::vector<double>> to_region_;
  std::map<char, std::vector<double>> to_type_;
  std::map<int, std::vector<double>> to_object_;
  std::map<int, std::vector<uint8_t>> object_success_;
  std::vector<double> unreachable_;  //!< returned for unknown regions, types and objects
  std::vector<uint8_t> nowhere_;     //!< returned for unknown objects
};

/// @brief The goal room type of an episode: goal_region_label, else (object goals) the type of
/// the target's region; 0 when unknown.
char goal_type(const sim::Building& b, const Episode& e);

/// @brief Scores one run against its episode (success, OSR, SPL parts, nav error, tags). Cheap:
/// table look-ups and one pass over the trajectory.
/// @throws std::invalid_argument on an empty trajectory or a viewpoint index out of range.
Outcome score_episode(const ScoringContext& ctx, const Episode& e, const EpisodeRun& run);

/// @brief Convenience for one-off scoring: builds a ScoringContext (ray casts for object
/// visibility) on every call, so loops over episodes should build one and use the overload above.
Outcome score_episode(const sim::Building& b, const Episode& e, const EpisodeRun& run);

/// @brief Aggregate metrics (metrics.json): rates in percent, unrounded.
struct Metrics {
  int episodes = 0;
  double sr = 0, osr = 0, spl = 0, spl_nearest = 0, rgs = 0, rgspl = 0, nav_error = 0;
  double wrong_room_rate = 0, wrong_room_stop_rate = 0;  //!< % of the failed entries
  std::map<char, std::map<char, int>> stop_confusion;  //!< goal code → stop code ('-': no region) → count
  std::map<std::string, int> tags;                     //!< every tag of kFailureTags, zeros included
  /// Hindsight on G (engine/hindsight.h): per entry, % of room entries whose type the step
  /// before's first imagined node named (null: no G, or no room entered) ...
  std::map<std::string, std::optional<double>> prediction_next_room_accuracy_per_episode;
  /// ... and its mean over the entries that have one (null when none has).
  std::optional<double> prediction_next_room_accuracy;
  /// @brief Sets both from per-entry values.
  void set_prediction_accuracy(const std::vector<std::pair<std::string, std::optional<double>>>& per_entry);
};

/// @brief SR, OSR, SPL, spl_nearest, RGS, RGSPL, nav error (means over the entries), the
/// wrong-room rates (over the failed entries), stop confusion and tag counts. Without entries (an
/// empty shard) the means are NaN — a mean of nothing, written null — not 0.
Metrics aggregate(const std::vector<Outcome>& outcomes);

/// @brief One SPL term S·ℓ/max(ℓ, p): 0 on failure, 1 when ℓ = p = 0.
double spl_term(bool success, double shortest, double path_length);

}  // namespace toponav::engine
