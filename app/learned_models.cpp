#include "app/learned_models.h"

#include <mutex>

#include "app/resources.h"
#include "engine/learned_perception.h"
#include "engine/room_classifier_input.h"

namespace toponav::app {

std::shared_ptr<const engine::Perception> learned_perception_for(const engine::AgentSpec& spec) {
  if (!spec.needs_pixels()) return nullptr;
  static std::mutex mu;
  static std::shared_ptr<const engine::Perception> loaded;
  std::lock_guard<std::mutex> lock(mu);
  if (!loaded) {
    const auto dir = resources_dir() / "models";
    loaded = engine::load_learned_perception(dir / engine::kRoomClassifierFile, dir / engine::kSameRoomFile);
  }
  return loaded;
}

}  // namespace toponav::app
