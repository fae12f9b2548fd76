#pragma once
/// @file
/// @brief What an eval results folder is a run of (run.json), and the folder's files written
/// and read as one set — shared by `eval` (whole runs, shards, interrupted runs and their
/// resumption) and `merge` (shards → exactly the files one run writes).
///
/// run.json: {"complete", "entries" (of the whole run, every shard), "episodes_digest" (FNV-1a
/// of the episodes file's bytes), "first", "end" (this folder's entries: [first, end) in file
/// order), "max_steps", "seed", "shard", "shards", "slots", "top_k", "view_evidence"
/// (AgentConfig::view_evidence; 0 when absent: runs before it), "buildings_digest"
/// (buildings_digest of --buildings)}. An interrupted run's folder
/// has "complete": false, no results.json at its top (nothing reads it as a finished run) and
/// the entries it finished under partial/ (results.json, outcomes.json, metrics.json), their
/// traces in traces/.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/metrics.h"
#include "engine/episode.h"  // trace_file_name
#include "engine/results_io.h"

namespace toponav::engine {

/// @brief run.json in memory.
struct EvalRun {
  std::map<std::string, std::string> slots;  //!< as metrics.json (the agent spec under "agent")
  uint64_t seed = 0;
  int max_steps = 0;
  int top_k = 0;
  double view_evidence = 0.0;
  std::string episodes_digest;  //!< 16 hex digits
  /// buildings_digest() of --buildings; "" in a run.json written before it was recorded (then
  /// not compared)
  std::string buildings_digest;
  int entries = 0;              //!< of the whole run
  int shard = 0, shards = 1;    //!< this folder is shard `shard` (0-based) of `shards`
  int first = 0, end = 0;       //!< its entries, in file order
  bool complete = true;
};

/// @brief The entries [first, end) of shard `shard` of `shards` over `entries` entries:
/// contiguous blocks in file order, sizes differing by at most one.
std::pair<int, int> shard_range(int entries, int shard, int shards);

/// @brief Parses `--shard I/N` (0 ≤ I < N). @throws sim::Error "--shard TEXT: …" in one line
std::pair<int, int> parse_shard(const std::string& text);

/// @brief The digest of a file's bytes (FNV-1a 64, hex). @throws sim::Error naming the file
std::string file_digest(const std::filesystem::path& file);

/// @brief A digest of a folder of buildings: every building folder's name and the bytes of its
/// graph files (connectivity.json, vp2room_label.json, building.json), in name order. Resuming
/// or merging runs over buildings that differ in any of them is refused (meshes are not read:
/// too large to hash at every start).
std::string buildings_digest(const std::filesystem::path& root);

void save_eval_run(const EvalRun& run, const std::filesystem::path& file);
/// @throws sim::Error "FILE: …" on a missing or malformed run.json
EvalRun load_eval_run(const std::filesystem::path& file);

/// @brief Whether `b` is the same run as `a` apart from the shard and progress fields; the first
/// difference as "agent G,P,M in A_NAME, G in B_NAME" (empty when the same).
std::string run_difference(const EvalRun& a, const EvalRun& b, const std::string& a_name, const std::string& b_name);

/// @brief Refuses to pair the entries of two results folders (diff, render and gui side by side)
/// when their run.json files say they ran different episodes files: one instr_id is then two
/// different episodes, or when they are one folder (a run against itself compares nothing).
/// Folders without run.json (older runs) are not compared.
/// @throws sim::Error "B: is a run of other episodes than A (…)" in one line
void check_comparable_runs(const std::filesystem::path& a, const std::filesystem::path& b, const std::string& hint = "");
/// @brief check_comparable_runs' first test alone: throws when `a` and `b` are one folder.
void refuse_same_run(const std::filesystem::path& a, const std::filesystem::path& b);

/// @brief One finished entry: what results.json, outcomes.json and metrics.json hold of it.
struct FinishedEntry {
  ResultEntry result;
  Outcome outcome;
  std::optional<double> next_room_accuracy;  //!< hindsight on G (engine/hindsight.h)
};


/// @brief Writes results.json, outcomes.json, metrics.json, outcomes.csv and metrics.csv of
/// `entries` (in this order) into `dir`. @return the metrics written
Metrics write_entry_files(const std::filesystem::path& dir, const std::vector<FinishedEntry>& entries,
                          const std::map<std::string, std::string>& slots);
/// @brief The same files from the outcomes and hindsight values in memory and each result
/// fetched (`result(i)`, in order) only as results.json is written: a run of any length holds
/// one trajectory at a time. Result i must be outcome i's entry.
Metrics write_entry_files(const std::filesystem::path& dir, const std::vector<Outcome>& outcomes,
                          const std::vector<std::optional<double>>& next_room_accuracy,
                          const std::function<ResultEntry(size_t)>& result,
                          const std::map<std::string, std::string>& slots);

/// @brief Reads the entries of `dir`'s results.json, outcomes.json and metrics.json (in file
/// order). @throws sim::Error naming the file when the three disagree on the entries
std::vector<FinishedEntry> load_entry_files(const std::filesystem::path& dir);

/// @brief Checks the trace a finished entry left: a regular file that load_trace reads whole
/// and that is the trace of `instr_id` — so --resume and merge never pass on a truncated or
/// foreign one. @return the buildings root the trace records
/// @throws sim::Error naming `trace`
std::string check_kept_trace(const std::filesystem::path& trace, const std::string& instr_id);

/// @brief A trace of `from` put at `to`: a hard link where the filesystem allows, else a copy
/// (eval never rewrites a trace in place, so the two names never diverge).
/// @throws sim::Error naming `from`
void link_or_copy(const std::filesystem::path& from, const std::filesystem::path& to);

/// @brief `toponav merge`: the shards of one run (every shard of it, once each) combined into
/// exactly the folder an unsharded run writes, at `out` (written atomically; `force` as eval).
/// @return the merged metrics
/// @throws sim::Error naming the shard (or `out`) for a missing, unfinished, foreign or
///   duplicated shard; nothing is written then
Metrics merge_results(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out, bool force);

}  // namespace toponav::engine
