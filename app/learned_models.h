#pragma once
/// @file
/// @brief The shipped learned modules, loaded once per process from resources/models/.
#include <memory>

#include "engine/agent_spec.h"
#include "engine/perception.h"

namespace toponav::app {

/// @brief The learned perception (room classifier + same-room MLP) when `spec` uses it, else null.
/// @throws models::Error "<file>: <what>" when a shipped weight file is missing or corrupt
std::shared_ptr<const engine::Perception> learned_perception_for(const engine::AgentSpec& spec);

}  // namespace toponav::app
