#include "engine/navigator_training.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "engine/evaluation.h"
#include "engine/navigator_features.h"
#include "models/ops.h"
#include "models/optim.h"
#include "models/parallel.h"
#include "sim/building_io.h"
#include "sim/error.h"

namespace toponav::engine {
namespace fs = std::filesystem;

namespace {

/// One episode's logits (open actions only) and teacher indices.
struct Rollout {
  std::vector<models::Var> logits;
  std::vector<int> teacher;
};

Rollout roll_out(const EpisodeWorld& w, const Episode& e, const AgentConfig& cfg, const AgentModules& modules, uint64_t seed) {
  Agent agent(*w.sim, w.truth, e, 0, cfg, modules);
  models::Rng rng(seed);
  agent.set_student_forcing([&rng] { return rng.uniform(); });
  Rollout r;
  while (!agent.done()) {
    const StepRecord rec = agent.step();
    const int C = static_cast<int>(rec.candidates.size());
    // the teacher among the open actions
    int teacher = -1;
    if (agent.distance_to_goal(rec.viewpoint_index) == 0.0 && !rec.stop_masked) {
      teacher = C;
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i < C; ++i) {
        const CandidateRecord& c = rec.candidates[static_cast<size_t>(i)];
        const double d = c.distance + agent.distance_to_goal(c.index);
        if (!c.masked && d < best) best = d, teacher = i;
      }
      if (teacher < 0 && rec.stop_masked) continue;  // no open action leads anywhere: nothing to imitate
      if (teacher < 0) teacher = C;                     // nothing open but STOP
    }
    models::Tensor mask({1, C + 1});
    bool any = false;
    for (int i = 0; i < C; ++i)
      if (rec.candidates[static_cast<size_t>(i)].masked && i != teacher) mask[static_cast<size_t>(i)] = -1e4f, any = true;
    if (rec.stop_masked && teacher != C) mask[static_cast<size_t>(C)] = -1e4f, any = true;
    models::Var l = agent.navigator_logits();
    if (any) l = models::add(l, models::constant(std::move(mask)));
    r.logits.push_back(l);
    r.teacher.push_back(teacher);
  }
  return r;
}

}  // namespace

models::NavigatorNet train_viewpoint_navigator(const fs::path& buildings, const std::vector<Episode>& episodes,
                                               const AgentConfig& agent, const AgentModules& modules, bool graph,
                                               const ViewpointTraining& opt, std::shared_ptr<sim::TextureStore> textures,
                                               std::vector<float>* curve, const std::function<void(int, float)>& progress) {
  if (episodes.empty()) throw sim::Error("train navigator", "no training episodes");
  if (opt.epochs < 1 || opt.batch < 1) throw sim::Error("train navigator", "epochs and batch must be at least 1");
  if (agent.spec.random) throw sim::Error("--agent", "the random agent has nothing to train");
  const std::map<std::string, EpisodeWorld> worlds = load_episode_worlds(buildings, episodes, agent.spec, modules, std::move(textures));
  models::Rng rng(opt.seed);
  models::NavigatorConfig nc = navigator_config(graph);
  nc.residual = opt.residual;
  auto net = std::make_shared<models::NavigatorNet>(nc, rng);
  AgentModules m = modules;
  m.navigator = {net, "learned navigator (in training)"};
  models::Adam adam(values_of(net->trainable()), {.lr = opt.lr});
  std::vector<size_t> order(episodes.size());
  std::iota(order.begin(), order.end(), size_t{0});
  for (int epoch = 0; epoch < opt.epochs; ++epoch) {
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng.index(static_cast<int>(i)))]);
    AgentConfig cfg = agent;
    cfg.seed = agent.seed * 1000003ull + static_cast<uint64_t>(epoch);  // fresh noisy draws each epoch
    double total = 0.0;
    for (size_t start = 0; start < order.size(); start += static_cast<size_t>(opt.batch)) {
      const size_t n = std::min(order.size() - start, static_cast<size_t>(opt.batch));
      std::vector<uint64_t> seeds(n);
      for (uint64_t& s : seeds) s = static_cast<uint64_t>(rng.uniform() * 9007199254740992.0);
      std::vector<Rollout> rollouts(n);
      models::parallel_for(static_cast<int>(n), [&](int k) {
        const Episode& e = episodes[order[start + static_cast<size_t>(k)]];
        rollouts[static_cast<size_t>(k)] = roll_out(worlds.at(e.scan), e, cfg, m, seeds[static_cast<size_t>(k)]);
      });
      adam.zero_grad();
      for (const Rollout& r : rollouts) {
        if (r.logits.empty()) continue;
        const models::Var loss = models::episode_loss(r.logits, r.teacher);
        total += static_cast<double>(loss->value[0]);
        models::backward(models::scale(loss, 1.0f / static_cast<float>(n)));
      }
      adam.step();
    }
    adam.zero_grad();
    const float mean = static_cast<float>(total / static_cast<double>(order.size()));
    if (curve) curve->push_back(mean);
    if (progress) progress(epoch, mean);
  }
  return *net;
}

}  // namespace toponav::engine
