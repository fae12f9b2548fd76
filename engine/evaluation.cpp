#include "engine/evaluation.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/atomic_file.h"
#include "engine/eval_run.h"
#include "engine/hindsight.h"
#include "core/interrupt.h"
#include "engine/results_io.h"
#include "engine/results_csv.h"
#include "engine/result_spill.h"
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

/// A finished job in memory: its outcome and hindsight (small); its results.json entry is in
/// the run's ResultSpill.
struct JobResult {
  Outcome outcome;
  std::optional<double> next_room_accuracy;
  bool done = false;   //!< ran to the end (its trace is written, its result spilled)
  std::string error;
  bool output_error = false;  //!< the error is the output's (a full disk), not the episodes file's
};

/// A trace that could not be written: the output's fault, so not reported as the episodes file's.
struct OutputWriteFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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

/// Runs one entry (an instruction of an episode) to the end: its result and outcome; its trace
/// is written to `traces` at once, so a run holds no trace in memory.
FinishedEntry run_job(const EvalConfig& cfg, const Episode& e, size_t instruction, const World& w,
                      const AgentModules& modules, const std::map<std::string, std::string>& slots, const fs::path& root,
                      const fs::path& traces) {
  FinishedEntry r;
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
    const fs::path file = traces / trace_file_name(r.result.instr_id);
    errno = 0;
    std::ofstream f(file, std::ios::binary);
    f << trace_json(t);
    f.close();
    if (!f)  // named where the user will look for it (the staging folder's name means nothing to them)
      throw OutputWriteFailed((cfg.out / "traces" / file.filename()).string() + ": cannot write" +
                              (errno ? std::string(" (") + std::strerror(errno) + ")" : std::string()));
  }
  return r;
}

/// Runs the jobs of `pending` (indices into `jobs`) on a pool of threads; each result lands in
/// its job's slot of `out`, so the order (and every byte written) is the same whatever the
/// number of threads. A stop request (Ctrl-C) starts no new job; the running ones finish.
void run_jobs(const EvalConfig& cfg, const std::vector<Episode>& episodes, const std::vector<Job>& jobs,
              const std::vector<size_t>& pending, const std::map<std::string, World>& worlds,
              const AgentModules& modules, const std::map<std::string, std::string>& slots, const fs::path& traces,
              ResultSpill& spill, std::vector<JobResult>& out) {
  const fs::path root = fs::absolute(cfg.buildings).lexically_normal();
  std::atomic<size_t> next{0};
  std::atomic<int> done{static_cast<int>(out.size() - pending.size())};
  std::atomic<bool> failed{false};
  std::mutex mu;
  const auto stop = cfg.stop ? cfg.stop : std::function<bool()>(toponav::interrupted);
  auto worker = [&] {
    for (size_t p = next++; p < pending.size(); p = next++) {
      if (failed || stop()) break;  // Ctrl-C: no new episode starts
      const size_t j = pending[p];
      try {
        const Episode& e = episodes[jobs[j].episode];
        FinishedEntry f = run_job(cfg, e, jobs[j].instruction, worlds.at(e.scan), modules, slots, root, traces);
        spill.put(j, f.result);
        out[j].outcome = std::move(f.outcome);
        out[j].next_room_accuracy = f.next_room_accuracy;
        out[j].done = true;
      } catch (const OutputWriteFailed& ex) {
        out[j].error = ex.what();
        out[j].output_error = true;
        failed = true;
      } catch (const std::exception& ex) {
        out[j].error = ex.what();
        failed = true;
      }
      const int d = ++done;
      if (cfg.progress) {
        std::lock_guard<std::mutex> lock(mu);
        cfg.progress(d, static_cast<int>(out.size()));
      }
    }
  };
  int threads = cfg.threads > 0 ? cfg.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<size_t>(1, pending.size()))));
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

/// The entries an interrupted run at `out` finished, by instr_id; its run.json must be `run`'s
/// and unfinished.
std::map<std::string, FinishedEntry> finished_at(const fs::path& out, const EvalRun& run, bool traces,
                                                 const fs::path& buildings) {
  if (!fs::is_directory(out)) throw sim::Error(out.string(), "nothing to resume: no such folder");
  const EvalRun earlier = load_eval_run(out / "run.json");
  if (earlier.complete)
    throw sim::Error(out.string(), "nothing to resume: the run there finished (drop --resume to run it again)");
  const std::string d = run_difference(earlier, run, "the stopped run", "this command");
  if (!d.empty()) throw sim::Error(out.string(), "cannot resume: another run (" + d + ")");
  if (earlier.shard != run.shard || earlier.shards != run.shards)
    throw sim::Error(out.string(), "cannot resume: the run there is shard " + std::to_string(earlier.shard) + "/" +
                                       std::to_string(earlier.shards) + ", not " + std::to_string(run.shard) + "/" +
                                       std::to_string(run.shards));
  std::map<std::string, FinishedEntry> done;
  for (FinishedEntry& e : load_entry_files(out / "partial")) {
    const fs::path trace = out / "traces" / trace_file_name(e.result.instr_id);
    if (traces) {
      // the traces record the buildings root as given: one through another path (a link to the
      // same folder) would leave the run's traces naming two roots, unlike an uninterrupted run's
      const std::string kept = check_kept_trace(trace, e.result.instr_id);
      if (const std::string now = trace_buildings_root(buildings); kept != now)
        throw sim::Error(out.string(), "cannot resume: the stopped run read its buildings from " + kept + ", this command from " +
                                           now + " (its traces record the path: give --buildings " + kept + ")");
    }
    done.emplace(e.result.instr_id, std::move(e));
  }
  return done;
}

/// Builds one folder in a staging folder beside OUT, then one rename replaces toponav's own
/// earlier output (checked again: a run takes minutes, and the user may have put files there).
void commit_results(const EvalConfig& cfg, toponav::StagingDir& staging) {
  toponav::check_output_folder(cfg.out, results_dir_layout(), cfg.force);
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
  using toponav::OutputEntry;
  static const toponav::OutputLayout files{{"results.json"}, {"outcomes.json"}, {"metrics.json"}, {"outcomes.csv"},
                                           {"metrics.csv"}};
  static const toponav::OutputLayout layout = [] {
    toponav::OutputLayout l = files;
    l.push_back({"run.json"});
    l.push_back(OutputEntry::folder_of("traces", {OutputEntry::file("*.json", toponav::OutputKind::kTrace)}));
    l.push_back(OutputEntry::folder_of("partial", files));  // a stopped run's finished entries
    return l;
  }();
  return layout;
}

EvalSummary run_eval(const EvalConfig& config) {
  EvalConfig cfg = config;
  std::vector<Episode> all_episodes = load_episodes(cfg.episodes);
  AgentModules modules = AgentModules::resolve(cfg.agent.spec, cfg.predictor, cfg.learned);
  modules.navigator = cfg.navigator;
  // β weighs the learned perception's views only: an oracle run records 0 (as runs before the
  // field), so its resumption and its shards do not depend on a number that changes nothing
  if (!modules.perception) cfg.agent.view_evidence = 0.0;
  EvalSummary summary;
  summary.slots = modules.slot_names(cfg.agent.spec);

  std::vector<Job> all_jobs;
  for (size_t i = 0; i < all_episodes.size(); ++i)
    for (size_t k = 0; k < all_episodes[i].instructions.size(); ++k) all_jobs.push_back({i, k});
  EvalRun run;
  run.slots = summary.slots;
  run.seed = cfg.agent.seed;
  run.max_steps = cfg.agent.max_steps;
  run.top_k = cfg.agent.top_k;
  run.view_evidence = cfg.agent.view_evidence;
  run.episodes_digest = file_digest(cfg.episodes);
  run.buildings_digest = buildings_digest(cfg.buildings);
  run.entries = static_cast<int>(all_jobs.size());
  run.shard = cfg.shard;
  run.shards = cfg.shards;
  std::tie(run.first, run.end) = shard_range(run.entries, cfg.shard, cfg.shards);

  // this folder's share: its jobs, and the episodes (and so the buildings) they need, moved
  // (an episode's jobs are consecutive, so each is taken once)
  std::vector<Episode> episodes;
  std::vector<Job> jobs;
  for (int j = run.first, last = -1; j < run.end; ++j) {
    const Job& job = all_jobs[static_cast<size_t>(j)];
    if (static_cast<int>(job.episode) != last) episodes.push_back(std::move(all_episodes[job.episode]));
    last = static_cast<int>(job.episode);
    jobs.push_back({episodes.size() - 1, job.instruction});
  }
  all_episodes = {};
  all_jobs = {};
  std::map<std::string, FinishedEntry> earlier = cfg.resume ? finished_at(cfg.out, run, cfg.write_traces, cfg.buildings) : std::map<std::string, FinishedEntry>{};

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

  toponav::StagingDir staging(cfg.out);
  const fs::path& tmp = staging.path();
  fs::create_directory(tmp / "traces");
  std::vector<JobResult> out(jobs.size());
  ResultSpill spill(tmp / "results.spill", jobs.size());
  std::vector<size_t> pending;
  for (size_t j = 0; j < jobs.size(); ++j) {
    const std::string id = episodes[jobs[j].episode].instr_id(jobs[j].instruction);
    const auto it = earlier.find(id);
    if (it == earlier.end()) {
      pending.push_back(j);
      continue;
    }
    spill.put(j, it->second.result);
    out[j].outcome = std::move(it->second.outcome);
    out[j].next_room_accuracy = it->second.next_room_accuracy;
    out[j].done = true;
    if (cfg.write_traces) link_or_copy(cfg.out / "traces" / trace_file_name(id), tmp / "traces" / trace_file_name(id));
  }
  summary.resumed = static_cast<int>(jobs.size() - pending.size());
  earlier.clear();

  const auto t0 = std::chrono::steady_clock::now();
  run_jobs(cfg, episodes, jobs, pending, worlds, modules, summary.slots, tmp / "traces", spill, out);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const JobResult& r : out)
    if (!r.error.empty()) {
      if (r.output_error) throw std::runtime_error(r.error);
      throw sim::Error(cfg.episodes.string(), r.error);
    }

  // the finished entries in file order: outcomes in memory, results read back from the spill
  std::vector<size_t> slot;
  std::vector<Outcome> outcomes;
  std::vector<std::optional<double>> hindsight;
  for (size_t j = 0; j < out.size(); ++j)
    if (out[j].done) {
      slot.push_back(j);
      outcomes.push_back(std::move(out[j].outcome));
      hindsight.push_back(out[j].next_room_accuracy);
    }
  out = {};
  summary.entries = static_cast<int>(outcomes.size());
  for (const Outcome& o : outcomes) summary.object_goal_entries += o.goal_object.has_value();
  const auto result = [&](size_t i) { return spill.get(slot[i]); };
  if (outcomes.size() < jobs.size()) {  // stopped (Ctrl-C): keep what finished, for --resume
    if (outcomes.size() == static_cast<size_t>(summary.resumed))
      throw toponav::Interrupted(cfg.out.string());  // nothing new: leave OUT as it was
    summary.metrics = write_entry_files(tmp / "partial", outcomes, hindsight, result, summary.slots);
    spill.remove();
    run.complete = false;
    save_eval_run(run, tmp / "run.json");
    commit_results(cfg, staging);
    throw toponav::Interrupted(cfg.out.string(), std::to_string(outcomes.size()) + " of " + std::to_string(jobs.size()) +
                                                     " entries finished and kept; the same command with --resume runs the rest");
  }
  summary.metrics = write_entry_files(tmp, outcomes, hindsight, result, summary.slots);
  spill.remove();
  save_eval_run(run, tmp / "run.json");
  commit_results(cfg, staging);
  return summary;
}

}  // namespace toponav::engine
