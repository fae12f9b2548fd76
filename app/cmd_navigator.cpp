// toponav train navigator: the learned navigator (models/navigator_net.h) by student-forcing
// imitation on train buildings. --level viewpoint (default) runs the agent of SPEC with the
// network as its navigator on --count area episodes generated on the buildings
// (engine/navigator_training.h); SPEC's G gives the graph variant. --level room trains on the buildings' room graphs
// (engine/room_navigation.h; docs/navigation.md): SPEC's G gives the variant that reads the
// observed graph and the CGGN's imagined rooms (the shipped predictor unless --predictor), no G
// the Baseline, which sees no graph; P* perfect room types, otherwise the noisy oracle (room
// graphs hold no pixels); P and M the rule layers. Writes WEIGHTS and <stem>_loss.png.
#include <chrono>
#include <cstdio>
#include <functional>

#include "app/commands.h"
#include "app/learned_models.h"
#include "app/resources.h"
#include "core/output_path.h"
#include "engine/agent_spec.h"
#include "engine/episode_generator.h"
#include "engine/navigator_training.h"
#include "models/parallel.h"
#include "engine/learned_prediction.h"
#include "engine/room_navigation.h"
#include "sim/error.h"
#include "ui/image_output.h"
#include "ui/perception_plots.h"

namespace toponav::app {
namespace fs = std::filesystem;

namespace {

using Trainer = std::function<models::NavigatorNet(std::vector<float>* losses, const std::function<void(int, float)>& progress)>;

/// Runs `train` with progress lines, then writes the weights and the loss curve.
int train_and_save(const TrainArgs& a, const std::string& title, int epochs, const fs::path& out, const fs::path& curve,
                   const Trainer& train) {
  const bool quiet = a.perception.quiet;
  std::vector<float> losses;
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const models::NavigatorNet net = train(&losses, [&](int epoch, float loss) {
    if (!quiet) std::fprintf(stderr, "train navigator: epoch %d/%d loss %.3f (%.0f s)\n", epoch + 1, epochs, loss, seconds());
  });
  net.save(out);
  ui::write_png_atomically(ui::draw_loss_curve({}, losses, "navigator " + title + " (student forcing), loss per epoch"), curve);
  std::fprintf(stderr, "train navigator: %.0f s -> %s, %s\n", seconds(), out.string().c_str(), curve.string().c_str());
  return 0;
}

/// --level viewpoint: the agent itself, on area episodes generated on the buildings.
int train_viewpoint(const TrainArgs& a, const engine::AgentSpec& spec, int epochs, const fs::path& out, const fs::path& curve) {
  const TrainNavigatorArgs& n = a.navigator;
  const std::vector<engine::Episode> episodes =
      engine::generate_episodes(engine::load_episode_sites(a.buildings, engine::Task::kArea), engine::Task::kArea, a.seed, n.count);
  const engine::AgentModules modules = shipped_modules(spec, n.predictor, kHeuristicNavigator);  // its navigator slot is the net in training
  if (a.perception.threads > 0) models::set_num_threads(a.perception.threads);
  engine::AgentConfig cfg;
  cfg.spec = spec;
  cfg.max_steps = n.max_steps;
  cfg.seed = a.seed;
  engine::ViewpointTraining opt;
  opt.seed = a.seed;
  opt.epochs = epochs;
  opt.residual = n.residual;
  const bool graph = spec.subgoal;
  if (!a.perception.quiet)
    std::fprintf(stderr, "train navigator: viewpoint level, %s (%s%s; perception %s), %zu episodes, %d epochs\n", spec.str().c_str(),
                 graph ? "graph + imagined rooms" : "Baseline: no graph", n.residual ? ", residual on the heuristic" : "",
                 modules.perception_name().c_str(), episodes.size(), epochs);
  return train_and_save(a, spec.str() + ", viewpoint level", epochs, out, curve, [&](std::vector<float>* losses, const auto& progress) {
    return engine::train_viewpoint_navigator(a.buildings, episodes, cfg, modules, graph, opt, furniture_textures(), losses, progress);
  });
}

/// --level room: the room task on the buildings' room graphs.
int train_room(const TrainArgs& a, const engine::AgentSpec& spec, int epochs, const fs::path& out, const fs::path& curve) {
  const TrainNavigatorArgs& n = a.navigator;
  if (spec.subgoal_oracle) throw sim::Error("--agent", "G* is not built at room level (use G: the CGGN)");
  const std::vector<engine::PredictorGraph> graphs = engine::load_predictor_graphs(a.buildings);
  // without G, predictor_for only reads --predictor (a wrong file fails now, as at viewpoint level)
  const std::shared_ptr<const engine::Predictor> predictor = predictor_for(spec, n.predictor);
  if (a.perception.threads > 0) models::set_num_threads(a.perception.threads);  // the rollouts' threads
  engine::RoomRunConfig rc;
  rc.max_steps = n.max_steps;
  rc.perfect = spec.perception_oracle;
  rc.map_rule = spec.map_rule;
  rc.stop_rule = spec.stop_rule;
  rc.predictor = predictor.get();
  rc.seed = a.seed;
  engine::RoomTraining opt;
  opt.seed = a.seed;
  opt.epochs = epochs;
  if (n.residual)  // the rule it corrects: rule_dfs_prior's type prior, counted on the same graphs
    opt.residual_on = std::make_shared<const engine::TypePrior>(engine::count_type_prior(graphs));
  if (!a.perception.quiet)
    std::fprintf(stderr, "train navigator: room level, %s (%s, %s perception), %zu graphs, %zu episodes, %d epochs\n",
                 spec.str().c_str(), spec.subgoal ? "graph + CGGN" : "Baseline: no graph",
                 spec.perception_oracle ? "perfect" : "noisy-oracle", graphs.size(), engine::room_episodes(graphs).size(), epochs);
  return train_and_save(a, spec.str() + ", room level", epochs, out, curve, [&](std::vector<float>* losses, const auto& progress) {
    return engine::train_room_navigator(graphs, spec.subgoal, rc, opt, losses, progress);
  });
}

}  // namespace

int cmd_train_navigator(const TrainArgs& a) {
  const engine::AgentSpec spec = engine::AgentSpec::parse(a.navigator.agent);
  if (spec.random) throw sim::Error("--agent", "the random agent has nothing to train");
  const fs::path out = a.out;
  const fs::path curve = out.parent_path() / (out.stem().string() + "_loss.png");
  toponav::check_output_file(curve, toponav::OutputKind::kPng);
  const int epochs = a.perception.epochs_given ? a.perception.epochs : 4;
  return a.navigator.level == "room" ? train_room(a, spec, epochs, out, curve) : train_viewpoint(a, spec, epochs, out, curve);
}

}  // namespace toponav::app
