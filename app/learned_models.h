#pragma once
/// @file
/// @brief The shipped modules of resources/ (graph predictor, type-Markov table, learned
/// perception), loaded when a spec needs them. Nothing is cached in the process: each caller
/// owns what it loaded.
#include <memory>
#include <string>

#include "engine/agent.h"
#include "engine/perception.h"
#include "engine/prediction.h"

namespace toponav::app {

/// `--predictor` value that selects the type-Markov stand-in instead of CGGN weights.
inline constexpr char kMarkovPredictor[] = "markov";

/// @brief The learned perception (room classifier + same-room MLP) when `spec` uses it, else null.
/// @throws toponav::Error "<file>: <what>" when a shipped weight file is missing or corrupt
std::shared_ptr<const engine::Perception> learned_perception_for(const engine::AgentSpec& spec);
/// @brief G when `spec` has an unstarred G, else null: the CGGN with `predictor` weights (""
/// = resources/models/predictor.tnw), or the type-Markov stand-in of resources/type_markov.json
/// when `predictor` is "markov".
/// @throws toponav::Error "<file>: <what>" when the file is missing or corrupt
std::shared_ptr<const engine::Predictor> predictor_for(const engine::AgentSpec& spec, const std::string& predictor = "");
/// @brief The slot implementations `spec` resolves to with the shipped resources (and `predictor`
/// as predictor_for takes it).
engine::AgentModules shipped_modules(const engine::AgentSpec& spec, const std::string& predictor = "");

}  // namespace toponav::app
