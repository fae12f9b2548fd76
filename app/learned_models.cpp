#include "app/learned_models.h"

#include "app/resources.h"
#include "engine/learned_perception.h"
#include "engine/room_classifier_input.h"

namespace toponav::app {

std::shared_ptr<const engine::Perception> learned_perception_for(const engine::AgentSpec& spec) {
  if (!spec.needs_pixels()) return nullptr;
  const auto dir = resources_dir() / "models";
  return engine::load_learned_perception(dir / engine::kRoomClassifierFile, dir / engine::kSameRoomFile);
}

std::shared_ptr<const engine::TypeMarkovTable> type_markov_for(const engine::AgentSpec& spec) {
  if (!spec.subgoal || spec.subgoal_oracle) return nullptr;
  return std::make_shared<const engine::TypeMarkovTable>(engine::load_type_markov(resources_dir() / "type_markov.json"));
}

engine::AgentModules shipped_modules(const engine::AgentSpec& spec) {
  return engine::AgentModules::resolve(spec, type_markov_for(spec), learned_perception_for(spec));
}

}  // namespace toponav::app
