#pragma once
/// @file
/// @brief The shipped modules of resources/ (type-Markov table, learned perception), loaded when a
/// spec needs them. Nothing is cached in the process: each caller owns what it loaded.
#include <memory>

#include "engine/agent.h"
#include "engine/perception.h"
#include "engine/type_markov.h"

namespace toponav::app {

/// @brief The learned perception (room classifier + same-room MLP) when `spec` uses it, else null.
/// @throws toponav::Error "<file>: <what>" when a shipped weight file is missing or corrupt
std::shared_ptr<const engine::Perception> learned_perception_for(const engine::AgentSpec& spec);
/// @brief The type-Markov table when `spec` has an unstarred G, else null.
std::shared_ptr<const engine::TypeMarkovTable> type_markov_for(const engine::AgentSpec& spec);
/// @brief The slot implementations `spec` resolves to with the shipped resources.
engine::AgentModules shipped_modules(const engine::AgentSpec& spec);

}  // namespace toponav::app
