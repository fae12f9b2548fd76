#include "engine/eval_run.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "core/input_path.h"
#include "core/output_path.h"
#include "engine/evaluation.h"
#include "engine/results_csv.h"
#include "engine/trace.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/json_file.h"

namespace toponav::engine {
namespace fs = std::filesystem;
using json = nlohmann::json;

std::pair<int, int> shard_range(int entries, int shard, int shards) {
  const auto at = [&](int k) { return static_cast<int>(static_cast<int64_t>(entries) * k / shards); };
  return {at(shard), at(shard + 1)};
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto bad = [&](const std::string& why) { return sim::Error("--shard " + text, why); };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad("not I/N (e.g. 0/4: the first of four shards)");
  const auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos)
      throw bad("not I/N with whole numbers (e.g. 0/4)");
    return std::stoi(s);
  };
  const int i = number(text.substr(0, slash)), n = number(text.substr(slash + 1));
  if (n < 1) throw bad("N must be at least 1");
  if (i >= n) throw bad("I counts from 0, so it must be below N (0.." + std::to_string(n - 1) + ")");
  return {i, n};
}

std::string file_digest(const fs::path& file) {
  toponav::check_input_file(file, "file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw sim::Error(file.string(), "cannot open (" + toponav::open_failure(file) + ")");
  uint64_t h = toponav::kFnv1aOffset;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    h = toponav::fnv1a(std::string_view(buf, static_cast<size_t>(in.gcount())), h);
    if (!in) break;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, h);
  return hex;
}

std::string buildings_digest(const fs::path& root) {
  std::vector<fs::path> dirs = sim::list_building_folders(root);
  std::sort(dirs.begin(), dirs.end());
  uint64_t h = toponav::kFnv1aOffset;
  const auto mix = [&](const std::string& s) {
    h = toponav::fnv1a("\xff", toponav::fnv1a(s, h));  // a separator no name holds
  };
  for (const fs::path& d : dirs) {
    mix(d.filename().string());
    for (const char* f : {"connectivity.json", "vp2room_label.json", "building.json"}) {
      std::error_code ec;
      mix(fs::is_regular_file(d / f, ec) ? file_digest(d / f) : std::string("-"));
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, h);
  return hex;
}

void save_eval_run(const EvalRun& r, const fs::path& file) {
  json j = {{"complete", r.complete}, {"entries", r.entries},   {"episodes_digest", r.episodes_digest},
                  {"first", r.first},       {"end", r.end},           {"max_steps", r.max_steps},
                  {"seed", r.seed},         {"shard", r.shard},       {"shards", r.shards},
                  {"slots", r.slots},       {"top_k", r.top_k},       {"view_evidence", r.view_evidence}};
  if (!r.buildings_digest.empty()) j["buildings_digest"] = r.buildings_digest;
  sim::write_json_atomically(file, j);
}

EvalRun load_eval_run(const fs::path& file) {
  if (!fs::exists(file))
    throw sim::Error(file.parent_path().string(), "not an eval results folder of this toponav (no run.json)");
  const json j = sim::read_json_file(file);
  const auto fail = [&](const std::string& what) { return sim::Error(file.string(), what); };
  if (!j.is_object()) throw fail("not a JSON object");
  const auto field = [&](const char* key) -> const json& {
    if (!j.contains(key)) throw fail(std::string("missing \"") + key + "\"");
    return j.at(key);
  };
  const auto integer = [&](const char* key) {
    const json& v = field(key);
    if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > 1000000000)
      throw fail(std::string("\"") + key + "\" is not a count");
    return v.get<int>();
  };
  EvalRun r;
  if (!field("complete").is_boolean()) throw fail("\"complete\" is not a boolean");
  r.complete = j.at("complete").get<bool>();
  r.entries = integer("entries");
  r.first = integer("first");
  r.end = integer("end");
  r.max_steps = integer("max_steps");
  r.top_k = integer("top_k");
  r.shard = integer("shard");
  if (j.contains("view_evidence")) {  // runs before the views were fused lack it (0)
    const json& v = j.at("view_evidence");
    if (!v.is_number() || !(v.get<double>() >= 0.0 && v.get<double>() <= kMaxViewEvidence))
      throw fail("\"view_evidence\" is not a number in [0, 10]");
    r.view_evidence = v.get<double>();
  }
  r.shards = integer("shards");
  if (!field("seed").is_number_unsigned() && !(j.at("seed").is_number_integer() && j.at("seed").get<int64_t>() >= 0))
    throw fail("\"seed\" is not a seed");
  r.seed = j.at("seed").get<uint64_t>();
  if (!field("episodes_digest").is_string()) throw fail("\"episodes_digest\" is not a string");
  r.episodes_digest = j.at("episodes_digest").get<std::string>();
  if (j.contains("buildings_digest")) {
    if (!j.at("buildings_digest").is_string()) throw fail("\"buildings_digest\" is not a string");
    r.buildings_digest = j.at("buildings_digest").get<std::string>();
  }
  const json& slots = field("slots");
  if (!slots.is_object()) throw fail("\"slots\" is not an object");
  for (const auto& [k, v] : slots.items()) {
    if (!v.is_string()) throw fail("slot \"" + k + "\" is not a string");
    r.slots[k] = v.get<std::string>();
  }
  if (r.shards < 1 || r.shard >= r.shards) throw fail("shard " + std::to_string(r.shard) + " of " + std::to_string(r.shards));
  if (shard_range(r.entries, r.shard, r.shards) != std::make_pair(r.first, r.end))
    throw fail("entries [" + std::to_string(r.first) + ", " + std::to_string(r.end) + ") are not shard " +
               std::to_string(r.shard) + "/" + std::to_string(r.shards) + " of " + std::to_string(r.entries));
  return r;
}

void refuse_same_run(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const fs::path ca = fs::weakly_canonical(a, ec), cb = fs::weakly_canonical(b, ec);
  if (!ec && ca == cb)
    throw sim::Error(b.string(), "is the same run as " + a.string() + ": a run against itself compares nothing");
}

void check_comparable_runs(const fs::path& a, const fs::path& b, const std::string& hint) {
  refuse_same_run(a, b);
  std::error_code ec;
  if (!fs::exists(a / "run.json", ec) || !fs::exists(b / "run.json", ec)) return;
  const EvalRun ra = load_eval_run(a / "run.json"), rb = load_eval_run(b / "run.json");
  if (ra.episodes_digest != rb.episodes_digest)
    throw sim::Error(b.string(), "is a run of other episodes than " + a.string() + " (episodes digest " + rb.episodes_digest +
                                     ", not " + ra.episodes_digest + "): their entries of one instr_id are different episodes" +
                                     (hint.empty() ? "" : " (" + hint + ")"));
}

namespace {

std::string view_evidence_text(double beta) {
  char t[32];
  std::snprintf(t, sizeof t, "%g", beta);
  return t;
}

}  // namespace

std::string run_difference(const EvalRun& a, const EvalRun& b, const std::string& a_name, const std::string& b_name) {
  const auto differ = [&](const std::string& what, const std::string& x, const std::string& y) {
    return what + " " + x + " in " + a_name + ", " + y + " in " + b_name;
  };
  const auto agent = [](const EvalRun& r) { return r.slots.count("agent") ? r.slots.at("agent") : std::string("?"); };
  if (agent(a) != agent(b)) return differ("agent", agent(a), agent(b));
  if (a.slots != b.slots) {
    for (const auto& [k, v] : b.slots)
      if (!a.slots.count(k) || a.slots.at(k) != v) return differ("slot " + k, a.slots.count(k) ? a.slots.at(k) : "(none)", v);
    return "the slots differ";
  }
  if (!a.buildings_digest.empty() && !b.buildings_digest.empty() && a.buildings_digest != b.buildings_digest)
    return differ("--buildings (digest of their graph files)", a.buildings_digest, b.buildings_digest);
  if (a.seed != b.seed) return differ("--seed", std::to_string(a.seed), std::to_string(b.seed));
  if (a.max_steps != b.max_steps) return differ("--max-steps", std::to_string(a.max_steps), std::to_string(b.max_steps));
  if (a.top_k != b.top_k) return differ("--top-k", std::to_string(a.top_k), std::to_string(b.top_k));
  if (a.view_evidence != b.view_evidence)
    return differ("--view-evidence", view_evidence_text(a.view_evidence), view_evidence_text(b.view_evidence));
  if (a.episodes_digest != b.episodes_digest || a.entries != b.entries)
    return differ("episodes", a.episodes_digest + " (" + std::to_string(a.entries) + " entries)",
                  b.episodes_digest + " (" + std::to_string(b.entries) + " entries)");
  return "";
}

Metrics write_entry_files(const fs::path& dir, const std::vector<FinishedEntry>& entries,
                          const std::map<std::string, std::string>& slots) {
  std::vector<Outcome> outcomes;  // the trajectories (most of an entry's bytes) are not copied
  std::vector<std::optional<double>> hindsight;
  for (const FinishedEntry& e : entries) {
    outcomes.push_back(e.outcome);
    hindsight.push_back(e.next_room_accuracy);
  }
  return write_entry_files(dir, outcomes, hindsight, [&](size_t i) { return entries[i].result; }, slots);
}

Metrics write_entry_files(const fs::path& dir, const std::vector<Outcome>& outcomes,
                          const std::vector<std::optional<double>>& next_room_accuracy,
                          const std::function<ResultEntry(size_t)>& result,
                          const std::map<std::string, std::string>& slots) {
  if (next_room_accuracy.size() != outcomes.size())
    throw std::invalid_argument("write_entry_files: one next-room accuracy per outcome");
  std::vector<std::pair<std::string, std::optional<double>>> hindsight;
  for (size_t i = 0; i < outcomes.size(); ++i) hindsight.emplace_back(outcomes[i].instr_id, next_room_accuracy[i]);
  Metrics m = aggregate(outcomes);
  m.set_prediction_accuracy(hindsight);
  ResultEntry current;  // one entry in memory at a time
  save_results(outcomes.size(), [&](size_t i) -> const ResultEntry& {
    current = result(i);
    if (current.instr_id != outcomes[i].instr_id)
      throw std::logic_error("write_entry_files: result " + current.instr_id + " beside outcome " + outcomes[i].instr_id);
    return current;
  }, dir / "results.json");
  save_outcomes(outcomes, dir / "outcomes.json");
  save_metrics(m, slots, dir / "metrics.json");
  save_outcomes_csv(outcomes, dir / "outcomes.csv");
  save_metrics_csv(m, slots, dir / "metrics.csv");
  return m;
}

std::vector<FinishedEntry> load_entry_files(const fs::path& dir) {
  const std::vector<ResultEntry> results = load_results(dir / "results.json");
  const std::vector<Outcome> outcomes = load_outcomes(dir / "outcomes.json");
  const MetricsFile metrics = load_metrics(dir / "metrics.json");
  if (outcomes.size() != results.size())
    throw sim::Error((dir / "outcomes.json").string(), std::to_string(outcomes.size()) + " entries, results.json has " +
                                                           std::to_string(results.size()));
  std::vector<FinishedEntry> out(results.size());
  const auto& per = metrics.metrics.prediction_next_room_accuracy_per_episode;
  for (size_t i = 0; i < results.size(); ++i) {
    if (outcomes[i].instr_id != results[i].instr_id)
      throw sim::Error((dir / "outcomes.json").string(), "entry " + std::to_string(i) + " is \"" + outcomes[i].instr_id +
                                                             "\", results.json's is \"" + results[i].instr_id + "\"");
    out[i].result = results[i];
    out[i].outcome = outcomes[i];
    const auto it = per.find(results[i].instr_id);
    if (it == per.end())
      throw sim::Error((dir / "metrics.json").string(), "no prediction accuracy for \"" + results[i].instr_id + "\"");
    out[i].next_room_accuracy = it->second;
  }
  if (per.size() != results.size())
    throw sim::Error((dir / "metrics.json").string(), "prediction accuracies of entries results.json does not hold");
  return out;
}

std::string check_kept_trace(const fs::path& trace, const std::string& instr_id) {
  toponav::check_input_file(trace, "trace");
  if (!fs::is_regular_file(trace)) throw sim::Error(trace.string(), "missing (the trace of a finished entry)");
  return load_entry_trace(trace, instr_id).buildings_root;
}

void link_or_copy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (!ec) return;
  if (!fs::is_regular_file(from)) throw sim::Error(from.string(), "missing (a trace of a finished entry)");
  if (!fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec) || ec)
    throw sim::Error(from.string(), "cannot copy to " + to.string() + ": " + ec.message());
}

Metrics merge_results(const std::vector<fs::path>& shards, const fs::path& out, bool force) {
  if (shards.empty()) throw sim::Error("merge", "no results folders given");
  const fs::path target = toponav::check_output_folder(out, results_dir_layout(), force);
  struct Shard {
    fs::path dir;
    EvalRun run;
  };
  std::vector<Shard> by_index;
  for (const fs::path& dir : shards) {
    if (!fs::is_directory(dir)) throw sim::Error(dir.string(), "not a folder");
    Shard s{dir, load_eval_run(dir / "run.json")};
    if (!s.run.complete)
      throw sim::Error(dir.string(), "an interrupted run: finish it first (the same eval command with --resume)");
    if (!by_index.empty()) {
      const EvalRun& a = by_index.front().run;
      const std::string d = run_difference(a, s.run, by_index.front().dir.string(), "this one");
      if (!d.empty()) throw sim::Error(dir.string(), "a shard of another run (" + d + ")");
      if (s.run.shards != a.shards)
        throw sim::Error(dir.string(), "one of " + std::to_string(s.run.shards) + " shards; " + by_index.front().dir.string() +
                                           " is one of " + std::to_string(a.shards));
    }
    for (const Shard& t : by_index)
      if (t.run.shard == s.run.shard)
        throw sim::Error(dir.string(), "shard " + std::to_string(s.run.shard) + "/" + std::to_string(s.run.shards) +
                                           " again (also " + t.dir.string() + ")");
    by_index.push_back(std::move(s));
  }
  std::sort(by_index.begin(), by_index.end(), [](const Shard& a, const Shard& b) { return a.run.shard < b.run.shard; });
  const int n = by_index.front().run.shards;
  if (static_cast<int>(by_index.size()) != n) {
    std::string missing;
    for (int k = 0, j = 0; k < n; ++k) {
      if (j < static_cast<int>(by_index.size()) && by_index[static_cast<size_t>(j)].run.shard == k) {
        ++j;
        continue;
      }
      missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(n);
    }
    throw sim::Error(target.string(), "shard " + missing + " missing: merge needs every shard of the run");
  }
  std::vector<FinishedEntry> entries;
  for (const Shard& s : by_index) {
    std::vector<FinishedEntry> part = load_entry_files(s.dir);
    if (static_cast<int>(part.size()) != s.run.end - s.run.first)
      throw sim::Error((s.dir / "results.json").string(), std::to_string(part.size()) + " entries; run.json says " +
                                                              std::to_string(s.run.end - s.run.first));
    for (FinishedEntry& e : part) {
      check_kept_trace(s.dir / "traces" / trace_file_name(e.result.instr_id), e.result.instr_id);
      entries.push_back(std::move(e));
    }
  }
  std::set<std::string> seen;
  for (const FinishedEntry& e : entries)
    if (!seen.insert(e.result.instr_id).second)
      throw sim::Error(target.string(), "entry \"" + e.result.instr_id + "\" is in two shards");

  toponav::StagingDir staging(target);
  const fs::path& tmp = staging.path();
  EvalRun whole = by_index.front().run;
  whole.shard = 0;
  whole.shards = 1;
  whole.first = 0;
  whole.end = whole.entries;
  const Metrics m = write_entry_files(tmp, entries, whole.slots);
  save_eval_run(whole, tmp / "run.json");
  fs::create_directory(tmp / "traces");
  size_t k = 0;
  for (const Shard& s : by_index)
    for (int i = s.run.first; i < s.run.end; ++i, ++k) {
      const std::string name = trace_file_name(entries[k].result.instr_id);
      link_or_copy(s.dir / "traces" / name, tmp / "traces" / name);
    }
  toponav::check_output_folder(target, results_dir_layout(), force);
  staging.commit();
  return m;
}

}  // namespace toponav::engine
