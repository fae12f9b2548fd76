#include "app/learned_models.h"

#include "app/resources.h"
#include "engine/learned_perception.h"
#include "engine/learned_prediction.h"
#include "engine/room_classifier_input.h"
#include "engine/type_markov.h"

namespace toponav::app {

std::shared_ptr<const engine::Perception> learned_perception_for(const engine::AgentSpec& spec, size_t memo_bytes) {
  if (!spec.needs_pixels()) return nullptr;
  const auto dir = resources_dir() / "models";
  return engine::load_learned_perception(dir / engine::kRoomClassifierFile, dir / engine::kSameRoomFile,
                                         dir / engine::kViewModelFile, memo_bytes);
}

std::shared_ptr<const engine::Predictor> predictor_for(const engine::AgentSpec& spec, const std::string& predictor) {
  if (!spec.subgoal || spec.subgoal_oracle) {
    // not used by this agent, but read all the same: a wrong --predictor fails now, not in the
    // next run that uses it (`eval --agent random --predictor /no/such.tnw` exited 0)
    if (!predictor.empty() && predictor != kMarkovPredictor) {
      if (std::filesystem::path(predictor).extension() == ".json")
        engine::load_type_markov(predictor);
      else
        engine::load_cggn_predictor(predictor);
    }
    return nullptr;
  }
  if (predictor == kMarkovPredictor)
    return engine::make_type_markov_predictor(engine::load_type_markov(resources_dir() / "type_markov.json"));
  if (std::filesystem::path(predictor).extension() == ".json")  // a table of `train markov`
    return engine::make_type_markov_predictor(engine::load_type_markov(predictor), predictor);
  return engine::load_cggn_predictor(predictor.empty() ? resources_dir() / "models" / engine::kPredictorFile
                                                       : std::filesystem::path(predictor));
}

engine::LearnedNavigator navigator_for(const engine::AgentSpec& spec, const std::string& navigator) {
  if (navigator == kHeuristicNavigator) return {};
  if (spec.random) {
    if (!navigator.empty()) engine::load_learned_navigator(navigator);  // unused, but checked (as --predictor)
    return {};
  }
  if (!navigator.empty()) return engine::load_learned_navigator(navigator);
  return engine::load_learned_navigator(resources_dir() / "models" / (spec.subgoal ? engine::kNavigatorFile : engine::kBaselineNavigatorFile));
}

engine::AgentModules shipped_modules(const engine::AgentSpec& spec, const std::string& predictor, const std::string& navigator) {
  engine::AgentModules m = engine::AgentModules::resolve(spec, predictor_for(spec, predictor), learned_perception_for(spec));
  m.navigator = navigator_for(spec, navigator);
  return m;
}

}  // namespace toponav::app
