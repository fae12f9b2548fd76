#pragma once
/// @file
/// @brief The `--agent SPEC` of DESIGN.md: random, baseline, or letters G, P, M (a star = that
/// slot uses ground truth), e.g. "G,P*,M". `P~` is P with the noisy oracle as its perception
/// (the labelled stand-in that was the unstarred P before the learned classifiers existed).
#include <string>

namespace toponav::engine {

/// @brief Which slots an agent uses and how. Parsed once, then read-only.
struct AgentSpec {
  bool random = false;            //!< uniform over candidates and STOP
  bool subgoal = false;           //!< G: subgoal from the predictor
  bool subgoal_oracle = false;    //!< G*: the true rooms ahead
  bool stop_rule = false;         //!< P: STOP masked unless the goal is in the top-k
  bool perception_oracle = false; //!< P*: ground-truth perception and localisation
  bool perception_noisy = false;  //!< P~: the noisy oracle (docs/engine.md) instead of the learned one
  bool map_rule = false;          //!< M: unvisited candidates first, backtrack to a frontier

  /// @brief Parses a spec; throws sim::Error("--agent", ...) on anything else.
  static AgentSpec parse(const std::string& spec);
  /// @brief The canonical spelling ("G,P*,M", "baseline", "random").
  std::string str() const;
  /// @brief True when perception is the learned one (unstarred: neither P* nor P~), which
  /// classifies rendered panoramas.
  bool needs_pixels() const { return !random && !perception_oracle && !perception_noisy; }
};

}  // namespace toponav::engine
