#pragma once
/// @file
/// @brief Student-forcing imitation of the viewpoint-level navigator (docs/navigation.md): each
/// training episode runs the real agent (engine/agent.h) with the network being trained as its
/// navigator, every action drawn from the navigator's probabilities after the rule layers; the
/// loss is the cross-entropy of each step's logits over the open actions against the teacher —
/// STOP at a success viewpoint, else the open candidate c minimising (hop length + geodesic
/// distance from c to the goal), which without rule layers is the shortest-path action from
/// wherever the agent is. Batches of episodes roll out in parallel; gradients are summed in
/// episode order, so the weights do not depend on the thread count.
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "engine/agent.h"
#include "engine/episode.h"
#include "models/navigator_net.h"
#include "sim/building.h"

namespace toponav::engine {

struct ViewpointTraining {
  int epochs = 4;
  int batch = 8;          //!< episodes per Adam step
  float lr = 1e-3f;
  uint64_t seed = 0;      //!< initialisation and every draw
  bool residual = false;  //!< the net corrects the heuristic's scores (models::NavigatorConfig::residual)
};

/// @brief Trains the navigator variant (`graph` = false: the Baseline) for the agent `agent`
/// (spec, max steps, top-k) with the slots `modules` (its navigator slot is ignored) on the
/// episodes of `buildings`. `curve` gets the mean loss per epoch.
/// @throws sim::Error on a missing building or an episode the spec cannot run
models::NavigatorNet train_viewpoint_navigator(const std::filesystem::path& buildings, const std::vector<Episode>& episodes,
                                               const AgentConfig& agent, const AgentModules& modules, bool graph,
                                               const ViewpointTraining& opt, std::shared_ptr<sim::TextureStore> textures,
                                               std::vector<float>* curve = nullptr,
                                               const std::function<void(int, float)>& progress = {});

}  // namespace toponav::engine
