#pragma once
/// @file
/// @brief `toponav eval`: runs an agent on every (episode, instruction), multi-threaded, and
/// writes the results directory of DESIGN.md (results.json, outcomes.json, metrics.json,
/// traces/, run.json). Each entry is seeded from the run's seed and its instr_id, and entries are
/// written in file order, so the thread count never changes a byte. Each trace goes to disk when
/// its entry ends and each results.json entry to a spill file read back in file order when the
/// results are written, so a run holds only the entries' outcomes in memory.
///
/// A run can be one shard of a larger one (--shard I/N: a contiguous block of the entries in
/// file order; `merge` combines the shards into exactly the files of the whole run), and a
/// stopped run (Ctrl-C) keeps the entries it finished, for --resume (engine/eval_run.h).
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "core/output_path.h"
#include "engine/agent.h"
#include "engine/metrics.h"
#include "engine/type_markov.h"

namespace toponav::engine {

struct EvalConfig {
  std::filesystem::path buildings;   //!< root folder of building folders
  std::filesystem::path episodes;    //!< episodes file
  AgentConfig agent;
  std::shared_ptr<const Predictor> predictor;     //!< required for an unstarred G
  std::shared_ptr<const Perception> learned;      //!< required for an unstarred P (neither P* nor P~)
  LearnedNavigator navigator;                     //!< empty: the heuristic navigator
  std::shared_ptr<sim::TextureStore> textures;    //!< where the buildings' furniture textures resolve
  int threads = 0;                   //!< 0 = hardware concurrency
  std::filesystem::path out;         //!< results directory (written atomically)
  bool force = false;                //!< --force: replace `out` even when it holds others' files
  bool write_traces = true;
  int shard = 0, shards = 1;         //!< --shard I/N: run only this block of the entries
  bool resume = false;               //!< --resume: `out` holds this run, stopped; run the entries it lacks
  /// Asked before each entry starts: true stops the run (it keeps what finished). Empty: Ctrl-C.
  std::function<bool()> stop;
  /// Progress callback (done, total); may be empty.
  std::function<void(int, int)> progress;
};

/// @brief What eval writes into its results folder (DESIGN.md "Results directory"), nothing else:
/// an existing folder holding anything more is not toponav's to replace (core/output_path.h).
const toponav::OutputLayout& results_dir_layout();

struct EvalSummary {
  Metrics metrics;
  std::map<std::string, std::string> slots;
  int entries = 0;                   //!< finished (this run's and `resumed`)
  int resumed = 0;                   //!< of them, taken from the stopped run (--resume)
  int object_goal_entries = 0;       //!< entries whose goal is an object (REVERIE-style)
  double seconds = 0.0;              //!< wall time of the episode runs (not the file writes)
};

/// @throws sim::Error on bad input (episodes file, a missing building, a spec that needs pixels
/// on a graph-only building, --resume of another run); nothing is written then.
/// @throws toponav::Interrupted when stopped: the entries finished (if any new) are kept in `out`.
EvalSummary run_eval(const EvalConfig& config);

/// @brief A building as episodes run on it: one simulator (copied per agent) and its ground truth.
struct EpisodeWorld {
  std::unique_ptr<sim::Simulator> sim;
  std::shared_ptr<const GroundTruth> truth;
};
/// @brief One EpisodeWorld per building of `episodes` (`buildings`/<scan>), simulators set up for
/// `spec` with `modules` (eval, navigator training).
/// @throws sim::Error for a missing building or a spec that needs pixels on a graph-only one
std::map<std::string, EpisodeWorld> load_episode_worlds(const std::filesystem::path& buildings,
                                                        const std::vector<Episode>& episodes, const AgentSpec& spec,
                                                        const AgentModules& modules,
                                                        std::shared_ptr<sim::TextureStore> textures);

}  // namespace toponav::engine
