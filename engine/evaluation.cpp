#include "engine/evaluation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/atomic_file.h"
#include "engine/hindsight.h"
#include "core/interrupt.h"
#include "engine/results_io.h"
#include "engine/results_csv.h"
#include "engine/trace.h"
#include "sim/building_io.h"
#include "sim/error.h"

namespace toponav::engine {
namespace fs = std::filesystem;

namespace {

struct World : EpisodeWorld {
  std::unique_ptr<ScoringContext> scoring;
};

struct Job {
  size_t episode = 0;
  size_t instruction = 0;
};

struct JobResult {
  ResultEntry result;
  Outcome outcome;
  std::string trace;  //!< JSON text
  std::optional<double> next_room_accuracy;  //!< hindsight on G (engine/hindsight.h)
  std::string error;
};

std::string file_name(const std::string& instr_id) {
  std::string s = instr_id;
  for (char& c : s)
    if (c == '/' || c == '\\') c = '_';
  return s + ".json";
}

/// One simulator, ground truth and scoring context per building, shared read-only by all workers.
std::map<std::string, World> load_worlds(const EvalConfig& cfg, const std::vector<Episode>& episodes,
                                         const AgentModules& modules) {
  std::map<std::string, World> worlds;
  for (auto& [scan, base] : load_episode_worlds(cfg.buildings, episodes, cfg.agent.spec, modules, cfg.textures)) {
    World w;
    static_cast<EpisodeWorld&>(w) = std::move(base);
    w.scoring = std::make_unique<ScoringContext>(w.sim->building(), w.sim->visibility());
    worlds.emplace(scan, std::move(w));
  }
  return worlds;
}

/// Runs one entry (an instruction of an episode) to the end: its result, outcome and trace.
JobResult run_job(const EvalConfig& cfg, const Episode& e, size_t instruction, const World& w,
                  const AgentModules& modules, const std::map<std::string, std::string>& slots, const fs::path& root) {
  JobResult r;
  Agent agent(*w.sim, w.truth, e, instruction, cfg.agent, modules);
  Trace t = cfg.write_traces ? trace_header(root, e, instruction, cfg.agent, slots) : Trace{};
  while (!agent.done()) t.steps.push_back(agent.step());
  r.next_room_accuracy = next_room_accuracy(t.steps);
  const sim::NavGraph& g = w.sim->building().nav;
  EpisodeRun run;
  run.instr_id = agent.instr_id();
  run.trajectory = agent.trajectory();
  run.stopped = agent.stopped();
  run.pred_obj_id = agent.grounded_object();
  r.outcome = score_episode(*w.scoring, e, run);
  r.result.instr_id = run.instr_id;
  r.result.pred_obj_id = e.obj_id ? run.pred_obj_id : std::nullopt;
  r.result.object_goal = e.obj_id.has_value();
  for (size_t s = 0; s < run.trajectory.size(); ++s)
    r.result.trajectory.push_back({g.viewpoints[run.trajectory[s]].id, agent.headings()[s], 0.0});
  if (cfg.write_traces) {
    record_result(t, agent);
    r.trace = trace_json(t);
  }
  return r;
}

/// Runs `jobs` on a pool of threads; each result lands in its job's slot, so the order (and every
/// byte written) is the same whatever the number of threads.
std::vector<JobResult> run_jobs(const EvalConfig& cfg, const std::vector<Episode>& episodes, const std::vector<Job>& jobs,
                                const std::map<std::string, World>& worlds, const AgentModules& modules,
                                const std::map<std::string, std::string>& slots) {
  std::vector<JobResult> out(jobs.size());
  const fs::path root = fs::absolute(cfg.buildings).lexically_normal();
  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::mutex mu;
  auto worker = [&] {
    for (size_t j = next++; j < jobs.size(); j = next++) {
      if (toponav::interrupted()) break;  // Ctrl-C: no new episode starts; run_eval writes nothing
      try {
        const Episode& e = episodes[jobs[j].episode];
        out[j] = run_job(cfg, e, jobs[j].instruction, worlds.at(e.scan), modules, slots, root);
      } catch (const std::exception& ex) {
        out[j].error = ex.what();
      }
      const int d = ++done;
      if (cfg.progress) {
        std::lock_guard<std::mutex> lock(mu);
        cfg.progress(d, static_cast<int>(jobs.size()));
      }
    }
  };
  int threads = cfg.threads > 0 ? cfg.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<size_t>(1, jobs.size()))));
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return out;
}

/// Writes the results folder (DESIGN.md): everything lands in a staging folder next to OUT, then
/// one rename replaces toponav's own earlier output.
void write_results_dir(const EvalConfig& cfg, const EvalSummary& summary, const std::vector<JobResult>& out) {
  std::vector<ResultEntry> results;
  std::vector<Outcome> outcomes;
  for (const JobResult& r : out) {
    results.push_back(r.result);
    outcomes.push_back(r.outcome);
  }
  toponav::StagingDir staging(cfg.out);
  const fs::path& tmp = staging.path();
  save_results(results, tmp / "results.json");
  save_outcomes(outcomes, tmp / "outcomes.json");
  save_metrics(summary.metrics, summary.slots, tmp / "metrics.json");
  save_outcomes_csv(outcomes, tmp / "outcomes.csv");
  save_metrics_csv(summary.metrics, summary.slots, tmp / "metrics.csv");
  fs::create_directory(tmp / "traces");
  if (cfg.write_traces)
    for (const JobResult& r : out) {
      toponav::throw_if_interrupted(cfg.out.string());  // the staging folder goes with the unwinding
      std::ofstream f(tmp / "traces" / file_name(r.result.instr_id), std::ios::binary);
      f << r.trace;
      if (!f) throw sim::Error((tmp / "traces").string(), "write failed");
    }
  // Checked again at the end: a run takes minutes, and the user may have put files there meanwhile.
  toponav::check_output_folder(cfg.out, results_dir_layout(), cfg.force);
  toponav::throw_if_interrupted(cfg.out.string());
  staging.commit();
}

}  // namespace

std::map<std::string, EpisodeWorld> load_episode_worlds(const fs::path& buildings, const std::vector<Episode>& episodes,
                                                        const AgentSpec& spec, const AgentModules& modules,
                                                        std::shared_ptr<sim::TextureStore> textures) {
  std::map<std::string, EpisodeWorld> worlds;
  for (const Episode& e : episodes) {
    if (worlds.count(e.scan)) continue;
    const fs::path dir = buildings / e.scan;
    if (!fs::is_directory(dir)) throw sim::Error(dir.string(), "building of episode " + e.path_id + " not found");
    auto b = std::make_shared<const sim::Building>(sim::load_building(dir, true, textures));
    if (spec.needs_pixels() && !b->has_geometry())
      throw sim::Error(dir.string(), "agent '" + spec.str() +
                                         "' needs panoramas (its perception is the learned one: neither P* nor P~); this building is graph-only");
    EpisodeWorld w;
    w.sim = std::make_unique<sim::Simulator>(b, agent_simulator_config(spec, modules));
    w.truth = GroundTruth::of(*w.sim);
    worlds.emplace(e.scan, std::move(w));
  }
  return worlds;
}

const toponav::OutputLayout& results_dir_layout() {
  static const toponav::OutputLayout layout{
      {"results.json"}, {"outcomes.json"}, {"metrics.json"}, {"outcomes.csv"}, {"metrics.csv"},
      {"traces", /*folder=*/true}};
  return layout;
}

EvalSummary run_eval(const EvalConfig& cfg) {
  const std::vector<Episode> episodes = load_episodes(cfg.episodes);
  AgentModules modules = AgentModules::resolve(cfg.agent.spec, cfg.predictor, cfg.learned);
  modules.navigator = cfg.navigator;
  EvalSummary summary;
  summary.slots = modules.slot_names(cfg.agent.spec);
  const std::map<std::string, World> worlds = load_worlds(cfg, episodes, modules);
  // every entry checked before any runs: a bad one fails now, not after the rest has run
  for (const Episode& e : episodes) {
    const World& w = worlds.at(e.scan);
    try {
      check_episode(w.sim->building(), e, w.sim->visibility());
    } catch (const sim::Error& err) {
      throw sim::Error(cfg.episodes.string(), err.what());
    }
  }
  std::vector<Job> jobs;
  for (size_t i = 0; i < episodes.size(); ++i)
    for (size_t k = 0; k < episodes[i].instructions.size(); ++k) jobs.push_back({i, k});

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<JobResult> out = run_jobs(cfg, episodes, jobs, worlds, modules, summary.slots);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  toponav::throw_if_interrupted(cfg.out.string());
  for (const JobResult& r : out)
    if (!r.error.empty()) throw sim::Error(cfg.episodes.string(), r.error);

  std::vector<Outcome> outcomes;
  for (const JobResult& r : out) outcomes.push_back(r.outcome);
  summary.metrics = aggregate(outcomes);
  std::vector<std::pair<std::string, std::optional<double>>> hindsight;
  for (const JobResult& r : out) hindsight.emplace_back(r.result.instr_id, r.next_room_accuracy);
  summary.metrics.set_prediction_accuracy(hindsight);
  summary.entries = static_cast<int>(jobs.size());
  for (const Outcome& o : outcomes) summary.object_goal_entries += o.goal_object.has_value();
  write_results_dir(cfg, summary, out);
  return summary;
}

}  // namespace toponav::engine
