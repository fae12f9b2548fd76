#pragma once
/// @file
/// @brief The shipped modules of resources/ (graph predictor, type-Markov table, learned
/// perception), loaded when a spec needs them. Nothing is cached in the process: each caller
/// owns what it loaded.
#include <memory>
#include <string>

#include "engine/agent.h"
#include "engine/learned_perception.h"
#include "engine/perception.h"
#include "engine/prediction.h"

namespace toponav::app {

/// `--predictor` value that selects the type-Markov stand-in instead of CGGN weights.
inline constexpr char kMarkovPredictor[] = "markov";

/// @brief The learned perception (room classifier + same-room MLP) when `spec` uses it, else null.
/// `memo_bytes` bounds its memo of network outputs (eval's --cache-mb).
/// @throws toponav::Error "<file>: <what>" when a shipped weight file is missing or corrupt
std::shared_ptr<const engine::Perception> learned_perception_for(
    const engine::AgentSpec& spec, size_t memo_bytes = engine::LearnedPerception::kDefaultMemoBytes);
/// @brief G when `spec` has an unstarred G, else null: the CGGN with `predictor` weights (""
/// = resources/models/predictor.tnw), or the type-Markov stand-in: of resources/type_markov.json
/// when `predictor` is "markov", of that table when it names a .json file (`train markov`).
/// @throws toponav::Error "<file>: <what>" when the file is missing or corrupt
std::shared_ptr<const engine::Predictor> predictor_for(const engine::AgentSpec& spec, const std::string& predictor = "");
/// `--navigator` value that selects the heuristic navigator (docs/engine.md).
inline constexpr char kHeuristicNavigator[] = "heuristic";
/// @brief The navigator `spec` runs with: `navigator` names a weight file, or "heuristic", or is
/// "" for the shipped default — resources/models/navigator.tnw (the graph variant) for a spec
/// with G, navigator_baseline.tnw (the Baseline) without; the random agent has none.
/// @throws toponav::Error "<file>: <what>" when the file is missing or corrupt
engine::LearnedNavigator navigator_for(const engine::AgentSpec& spec, const std::string& navigator = "");
/// @brief The slot implementations `spec` resolves to with the shipped resources (and `predictor`,
/// `navigator` as predictor_for and navigator_for take them).
engine::AgentModules shipped_modules(const engine::AgentSpec& spec, const std::string& predictor = "",
                                     const std::string& navigator = kHeuristicNavigator);

}  // namespace toponav::app
