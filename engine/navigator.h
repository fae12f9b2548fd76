#pragma once
/// @file
/// @brief The heuristic navigator: documented scores for each candidate and STOP, and the rule
/// layers P, M (and G through the subgoal) as switches (docs/engine.md gives the formulas).
#include <map>
#include <vector>

#include "engine/agent_spec.h"
#include "engine/step_record.h"
#include "sim/simulator.h"

namespace toponav::engine {

/// @brief Weights of the score formulas (docs/engine.md).
struct NavigatorWeights {
  double goal_view = 2.0;     //!< × p(goal type | view towards c) × (1 − p(goal | current room))
  double subgoal_view = 1.0;  //!< × Σ_t subgoal(t)·p(t | view towards c)      (G only)
  double unvisited = 0.5;     //!< frontier bonus for a candidate not yet entered
  double progress = 1.0;      //!< × map progress towards the nearest known target room
  double stop_gain = 4.0;     //!< STOP logit = stop_gain · p(goal | current room) + stop_bias
  double stop_bias = -1.0;
};

/// @brief What the agent has seen of the graph: visited viewpoints, their candidates, and the
/// positions of every viewpoint it has stood at or seen as a candidate (from its observations).
struct KnownMap {
  std::map<int, std::vector<int>> neighbours;  //!< visited viewpoint → its candidates
  std::map<int, int> visits;                   //!< viewpoint → times entered
  std::map<int, Eigen::Vector3d> positions;    //!< viewpoint → camera centre, m (observed)
  bool visited(int vp) const { return visits.count(vp) > 0; }
  bool has_frontier(int vp) const;             //!< a visited viewpoint with an unvisited candidate
  /// @brief Records what an observation shows: its viewpoint's candidates and their positions.
  void observe(const sim::Observation& o);
  /// @brief Straight-line distance between two known viewpoints, m.
  double distance(int a, int b) const;
  /// @brief First hop from `from` towards the nearest visited viewpoint that has an unvisited
  /// candidate, walking visited viewpoints only (metres); -1 when there is none.
  int backtrack_hop(int from) const;
};

struct NavigatorInput {
  const AgentSpec* spec = nullptr;
  const NavigatorWeights* weights = nullptr;
  char goal = 0;
  int top_k = 3;
  bool object_goal = false;
  bool goal_object_visible = false;  //!< object goals: an object of the goal class is in view
  const KnownMap* map = nullptr;
  int viewpoint = -1;
};

/// @brief Fills the candidates' logits, probabilities and masks and the STOP fields of `rec`
/// (whose perception, graph, room and prediction are set), and returns the chosen action:
/// the highest unmasked logit (ties: lowest candidate index, STOP last); -1 = STOP.
/// = score_heuristic, then apply_rules.
int navigate(StepRecord& rec, const NavigatorInput& in);

/// @brief The scoring layer of the heuristic navigator: every candidate's logit (and its
/// `visited` and `progress`) and the STOP logit (docs/engine.md).
void score_heuristic(StepRecord& rec, const NavigatorInput& in);
/// @brief The rule layers on whatever scored the record (the heuristic or the learned
/// navigator): P masks STOP, M masks candidates (needs `visited` set); then the softmax over
/// unmasked actions and the choice — the best, or with `sample` in [0, 1) the action whose
/// cumulative probability passes it (student forcing). -1 = STOP.
int apply_rules(StepRecord& rec, const NavigatorInput& in, double sample = -1.0);

}  // namespace toponav::engine
