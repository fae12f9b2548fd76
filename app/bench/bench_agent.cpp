// toponav bench: the agent — one step per slot configuration, and `eval` end to end.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/bench/bench_common.h"
#include "app/learned_models.h"
#include "app/resources.h"
#include "engine/agent.h"
#include "engine/evaluation.h"
#include "engine/geodesic.h"
#include "models/parallel.h"
#include "sim/building_io.h"
#include "sim/procgen/generator.h"

namespace toponav::app {
std::shared_ptr<const sim::Building> building_with_rooms(int rooms, const Furniture& furniture) {
  for (int k = 0;; ++k) {
    auto b = std::make_shared<const sim::Building>(sim::generate_building("test", 0, k, *furniture));
    if (static_cast<int>(b->regions.size()) >= rooms || k > 200) return b;
  }
}

std::vector<engine::Episode> bench_episodes(const sim::Building& b, int count) {
  std::vector<engine::Episode> out;
  const std::string goals = "kbahlodef";
  for (int i = 0; static_cast<int>(out.size()) < count && i < 100 * count; ++i) {
    const char goal = goals[i % goals.size()];
    const int start = (i * 13) % b.nav.size();
    const auto targets = engine::viewpoints_of_type(b.nav, goal);
    if (targets.empty() || b.nav.viewpoints[start].region_code == goal) continue;
    engine::Episode e;
    e.scan = b.id;
    e.path_id = b.id + "-" + std::to_string(i);
    e.instructions = {"go to the room"};
    e.goal_region_label = goal;
    for (int v : engine::shortest_path(b.nav, start, targets)) e.path.push_back(b.nav.viewpoints[v].id);
    if (!e.path.empty()) out.push_back(e);
  }
  return out;
}


namespace {

/// Steps agents of `cfg` through `episodes` on `world`, one step per iteration; a new episode
/// starts (untimed) when one ends, with the modules `modules_for_episode` gives it.
void step_agents(benchmark::State& state, const sim::Simulator& world, const std::vector<engine::Episode>& episodes,
                 const engine::AgentConfig& cfg, const std::function<engine::AgentModules()>& modules_for_episode) {
  const auto truth = engine::GroundTruth::of(world);
  size_t e = 0;
  auto agent = std::make_unique<engine::Agent>(world, truth, episodes[e], 0, cfg, modules_for_episode());
  for (auto _ : state) {
    if (agent->done()) {
      state.PauseTiming();
      e = (e + 1) % episodes.size();
      agent = std::make_unique<engine::Agent>(world, truth, episodes[e], 0, cfg, modules_for_episode());
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(agent->step());
  }
}

/// One agent step (perceive, map, predict, navigate, act; no rendering) on a ≥ 30-room building.
void bm_agent_step(benchmark::State& state, const std::string& spec, Furniture furniture) {
  const auto b = building_with_rooms(30, furniture);
  engine::AgentConfig cfg;
  cfg.spec = engine::AgentSpec::parse(spec);
  cfg.max_steps = 50;
  const auto modules = shipped_modules(cfg.spec);
  const sim::Simulator world(b, engine::agent_simulator_config(cfg.spec, modules));
  step_agents(state, world, bench_episodes(*b, 64), cfg, [&] { return modules; });
  state.counters["rooms"] = static_cast<double>(b->regions.size());
  state.counters["viewpoints"] = b->nav.size();
}

/// One step of the learned agent (G,P,M: room classifier + views + same-room + CGGN + navigator)
/// on a 30-room building with its panoramas rendered beforehand (a panorama cache warmed on every
/// viewpoint), so the figure is the compute only. Each episode gets fresh learned modules, so
/// every first visit runs the classifier (eval shares them across episodes and memoises more).
/// `navigator`: "heuristic", or "" for the shipped learned navigator.
void bm_agent_step_learned(benchmark::State& state, Furniture furniture, std::string navigator) {
  const auto b = building_with_rooms(30, furniture);
  engine::AgentConfig cfg;
  cfg.spec = engine::AgentSpec::parse("G,P,M");
  cfg.max_steps = 50;
  models::set_num_threads(1);
  sim::SimulatorConfig sc = engine::agent_simulator_config(cfg.spec, shipped_modules(cfg.spec));
  sc.cache_bytes = size_t{1} << 30;
  const sim::Simulator world(b, sc);
  {
    sim::Simulator warm(world);
    for (const sim::Viewpoint& v : b->nav.viewpoints)
      if (v.included) benchmark::DoNotOptimize(warm.reset({v.id, 0.0}).world_panorama->get().rgb.data());
  }
  step_agents(state, world, bench_episodes(*b, 64), cfg, [&] { return shipped_modules(cfg.spec, "", navigator); });
  models::set_num_threads(0);
  state.counters["rooms"] = static_cast<double>(b->regions.size());
}

/// `eval` of 400 area episodes on 4 generated test buildings (files and traces included). With a
/// learned spec every iteration gets a fresh perception (its memo empty), so each viewpoint's
/// world panorama is rendered and classified again, as in one `toponav eval` run.
void bm_eval(benchmark::State& state, std::string spec, Furniture furniture) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("toponav_bench_eval_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::vector<engine::Episode> all;
  for (int k = 0; k < 4; ++k) {
    const sim::Building b = sim::generate_building("test", 0, k, *furniture);
    sim::write_building(b, root / "buildings" / b.id);
    const auto eps = bench_episodes(b, 100);
    all.insert(all.end(), eps.begin(), eps.end());
  }
  engine::save_episodes(all, root / "episodes.json");
  engine::EvalConfig cfg;
  cfg.buildings = root / "buildings";
  cfg.episodes = root / "episodes.json";
  cfg.agent.spec = engine::AgentSpec::parse(spec);
  cfg.predictor = predictor_for(cfg.agent.spec, "");
  cfg.navigator = navigator_for(cfg.agent.spec, kHeuristicNavigator);
  cfg.textures = furniture_textures();
  cfg.threads = static_cast<int>(state.range(0));
  cfg.out = root / "results";
  cfg.force = true;
  for (auto _ : state) {
    state.PauseTiming();
    cfg.learned = learned_perception_for(cfg.agent.spec);
    state.ResumeTiming();
    benchmark::DoNotOptimize(engine::run_eval(cfg).entries);
  }
  state.counters["episodes/s"] = benchmark::Counter(static_cast<double>(state.iterations() * all.size()),
                                                    benchmark::Counter::kIsRate);
  fs::remove_all(root);
}

}  // namespace

void register_agent_benchmarks(Furniture furniture) {
  benchmark::RegisterBenchmark("agent/step/G,P~,M", bm_agent_step, std::string("G,P~,M"), furniture)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("agent/step/G*,P*,M", bm_agent_step, std::string("G*,P*,M"), furniture)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("agent/step/G,P,M_learned_prerendered_1thread", bm_agent_step_learned, furniture,
                               std::string(kHeuristicNavigator))
      ->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("agent/step/G,P,M_learned_prerendered_learned_navigator_1thread", bm_agent_step_learned,
                               furniture, std::string())
      ->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("eval/oracle_G*,P*,M/threads", bm_eval, std::string("G*,P*,M"), furniture)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("eval/learned_G,P,M/threads", bm_eval, std::string("G,P,M"), furniture)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
}

}  // namespace toponav::app
