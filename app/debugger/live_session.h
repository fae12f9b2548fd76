#pragma once
/// @file
/// @brief Live mode: an engine::Agent stepped by the user, and branches. Overriding step k of a
/// branch copies the agent as it was before step k (Agent is copyable), forces the chosen action
/// and keeps the result as a new branch, so both continuations stay available side by side.
/// No GL here: the window draws the branches' traces like any replay.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/agent.h"
#include "engine/trace.h"
#include "sim/building.h"

namespace toponav::app {

/// @brief One continuation of the episode.
struct Branch {
  std::string name;                  //!< "main", "override @3 -> a1b2c3d4", "G*,P*,M"
  engine::Trace trace;               //!< steps so far (shared prefix included)
  std::vector<engine::Agent> before; //!< the agent before each of trace.steps
  engine::Agent agent;               //!< the agent after the last step
  int parent = -1;                   //!< branch it forked from (-1: none)
  int fork_step = -1;                //!< index of its first own step
};

/// @brief The agent a trace was recorded with, at the episode start: its spec, max steps, top-k
/// and seed, its instruction (found by instr_id), the type-Markov table from resources/ when the
/// spec has an unstarred G, no rendering (the window renders panoramas itself).
/// @throws sim::Error naming the trace's instr_id when the building is missing or the trace's
/// episode or spec cannot make an agent
engine::Agent agent_for_trace(const engine::Trace& trace, std::shared_ptr<const sim::Building> building);
/// @brief A fresh agent for live mode on instruction 0 of `episode` (shipped modules, seed 0, no
/// rendering). @throws sim::Error on a bad spec or episode
engine::Agent live_agent(std::shared_ptr<const sim::Building> building, const engine::Episode& episode,
                         const std::string& spec, int max_steps, int top_k);

class LiveSession {
 public:
  /// @param trace_header the trace fields other than steps (building root and id, episode, agent)
  LiveSession(engine::Agent agent, engine::Trace trace_header);
  /// @brief Replay branching: branch "main" is `trace` itself (its recorded steps, as the file
  /// says), with the agent reconstructed before each step by re-running `agent` (at the episode
  /// start) through the trace's actions — the agent is deterministic given spec and seed, so the
  /// re-run must choose what the trace recorded (recorded overrides are forced again).
  /// @throws sim::Error naming the trace when the re-run chooses otherwise at some step
  static LiveSession from_trace(engine::Agent agent, const engine::Trace& trace);
  /// @brief The re-run's own records of branch 0 (from_trace only; for tests).
  const std::vector<engine::StepRecord>& rerun_steps() const { return rerun_; }

  int size() const { return static_cast<int>(branches_.size()); }
  const Branch& branch(int i) const { return branches_.at(static_cast<size_t>(i)); }

  /// @brief One more step of branch `b` (its own choice); false when it is done.
  bool step(int b);
  /// @brief Steps branch `b` until done.
  void run(int b);
  /// @brief A new branch: branch `b` up to step k, then `forced` (a candidate id, "" = STOP)
  /// at step k, then `continue_steps` more of the agent's own steps (-1 = to the end).
  /// Returns its index. @throws sim::Error when `forced` names no candidate of step k
  int override_step(int b, int k, const std::string& forced, int continue_steps = -1);
  /// @brief A new branch running `agent` (e.g. another spec on the same episode) to the end.
  int add_branch(engine::Agent agent, const std::string& name);

 private:
  void push(Branch& br, const std::optional<std::string>& forced);
  engine::Trace header_;
  std::vector<Branch> branches_;
  std::vector<engine::StepRecord> rerun_;
};

}  // namespace toponav::app
