#include "sim/json_file.h"
#include "engine/results_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "engine/geodesic.h"
#include "engine/metrics.h"
#include "sim/bounds.h"
#include "sim/error.h"
#include "sim/region_codes.h"

namespace toponav::engine {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string code_string(char c) { return std::string(1, c ? c : '-'); }

/// JSON has no infinity: unreachable distances are null.
json distance_json(double d) { return std::isfinite(d) ? json(d) : json(nullptr); }

/// Typed access to one object's fields; every problem names the file and the entry.
class Fields {
 public:
  Fields(const fs::path& file, const json& obj, std::string where)
      : file_(file.string()), obj_(obj), where_(std::move(where)) {
    if (!obj_.is_object()) fail("not an object");
  }
  [[noreturn]] void fail(const std::string& problem) const { throw sim::Error(file_, where_ + ": " + problem); }
  bool has(const char* key) const { return obj_.contains(key); }
  const json& at(const char* key) const {
    if (!obj_.contains(key)) fail(std::string("missing \"") + key + "\"");
    return obj_.at(key);
  }
  std::string str(const char* key) const { return checked(key, at(key).is_string(), "a string").get<std::string>(); }
  bool boolean(const char* key) const { return checked(key, at(key).is_boolean(), "a boolean").get<bool>(); }
  int integer(const char* key) const {
    return checked(key, at(key).is_number_integer(), "an integer").get<int>();
  }
  double number(const char* key) const { return checked(key, at(key).is_number(), "a number").get<double>(); }
  /// A length in metres: a number in [0, 1e6].
  double length(const char* key) const {
    const double v = number(key);
    if (!(v >= 0.0 && v <= sim::kMaxCoordinate)) fail(std::string("\"") + key + "\" is not a length in [0, 1e6] m");
    return v;
  }
  /// A count of steps: an integer in [0, 100000] (eval's --max-steps range).
  int steps(const char* key) const {
    const int v = integer(key);
    if (v < 0 || v > 100000) fail(std::string("\"") + key + "\" is not a step count in 0 .. 100000");
    return v;
  }
  /// A distance: a length, or null for unreachable.
  double distance(const char* key) const {
    const json& j = at(key);
    return j.is_null() ? kUnreachable : length(key);
  }
  /// A one-letter code; "-" means none (0).
  char code(const char* key) const {
    const std::string s = str(key);
    if (s.size() != 1 || (s != "-" && !sim::region_code_index(s[0])))
      fail(std::string("\"") + key + "\" is not a region code (or \"-\")");
    return s == "-" ? 0 : s[0];
  }

 private:
  const json& checked(const char* key, bool ok, const char* what) const {
    if (!ok) fail(std::string("\"") + key + "\" is not " + what);
    return obj_.at(key);
  }
  std::string file_;
  const json& obj_;
  std::string where_;
};

const json& array_of(const fs::path& file, const json& j) {
  if (!j.is_array()) throw sim::Error(file.string(), "not a JSON array");
  return j;
}

void check_unique(const fs::path& file, std::set<std::string>& seen, const std::string& id) {
  if (!seen.insert(id).second) throw sim::Error(file.string(), "duplicate instr_id \"" + id + "\"");
}

/// read_json_file of a results folder's file, saying so when the folder is a stopped run's.
json read_results_file(const fs::path& file) {
  if (!fs::exists(file) && fs::is_directory(file.parent_path() / "partial") && fs::exists(file.parent_path() / "run.json"))
    throw sim::Error(file.parent_path().string(),
                     "a stopped eval run (its finished entries are under partial/): finish it with the same eval command and --resume");
  return sim::read_json_file(file);
}

}  // namespace

void save_results(const std::vector<ResultEntry>& results, const fs::path& file) {
  save_results(results.size(), [&](size_t i) -> const ResultEntry& { return results[i]; }, file);
}

void save_results(size_t count, const std::function<const ResultEntry&(size_t)>& entry, const fs::path& file) {
  sim::write_json_array_atomically(file, count, [&](size_t i) {
    const ResultEntry& r = entry(i);
    json traj = json::array();
    for (const TrajectoryPoint& p : r.trajectory) traj.push_back(json::array({p.viewpoint, p.heading, p.elevation}));
    json j = {{"instr_id", r.instr_id}, {"trajectory", std::move(traj)}};
    if (r.pred_obj_id) {
      j["predObjId"] = *r.pred_obj_id;
    } else if (r.object_goal) {
      j["predObjId"] = nullptr;
    }
    return j;
  });
}

std::vector<ResultEntry> load_results(const fs::path& file) {
  const json j = read_results_file(file);
  std::vector<ResultEntry> out;
  std::set<std::string> seen;
  for (const json& e : array_of(file, j)) {
    const Fields f(file, e, "entry " + std::to_string(out.size()));
    ResultEntry r;
    r.instr_id = f.str("instr_id");
    check_unique(file, seen, r.instr_id);
    const json& traj = f.at("trajectory");
    if (!traj.is_array() || traj.empty()) f.fail("\"trajectory\" is not a non-empty array");
    for (const json& p : traj) {
      if (!p.is_array() || p.size() != 3 || !p[0].is_string() || !p[1].is_number() || !p[2].is_number())
        f.fail("a trajectory point is not [viewpoint, heading, elevation]");
      r.trajectory.push_back({p[0].get<std::string>(), p[1].get<double>(), p[2].get<double>()});
    }
    r.object_goal = f.has("predObjId");
    if (f.has("predObjId") && !f.at("predObjId").is_null()) r.pred_obj_id = f.integer("predObjId");
    out.push_back(std::move(r));
  }
  return out;
}

void save_outcomes(const std::vector<Outcome>& outcomes, const fs::path& file) {
  sim::write_json_array_atomically(file, outcomes.size(), [&](size_t i) {
    const Outcome& o = outcomes[i];
    json j = {
        {"instr_id", o.instr_id},
        {"success", o.success},
        {"oracle_success", o.oracle_success},
        {"stopped", o.stopped},
        {"stop_viewpoint", o.stop_viewpoint},
        {"stop_region", o.stop_region},
        {"stop_type", code_string(o.stop_type)},
        {"goal", code_string(o.goal)},
        {"steps", o.steps},
        {"path_length", o.path_length},
        {"shortest_to_stop_region", distance_json(o.shortest_to_stop_region)},
        {"shortest_to_goal", distance_json(o.shortest_to_goal)},
        {"nav_error", distance_json(o.nav_error)},
        {"grounded", o.grounded},
        {"tags", o.tags},
    };
    if (o.goal_object) j["goal_object"] = *o.goal_object;
    return j;
  });
}

std::vector<Outcome> load_outcomes(const fs::path& file) {
  const json j = read_results_file(file);
  std::vector<Outcome> out;
  std::set<std::string> seen;
  for (const json& e : array_of(file, j)) {
    const Fields f(file, e, "entry " + std::to_string(out.size()));
    Outcome o;
    o.instr_id = f.str("instr_id");
    check_unique(file, seen, o.instr_id);
    o.success = f.boolean("success");
    o.stopped = f.boolean("stopped");
    o.stop_viewpoint = f.str("stop_viewpoint");
    o.stop_region = f.integer("stop_region");
    o.stop_type = f.code("stop_type");
    o.goal = f.code("goal");
    o.steps = f.steps("steps");
    o.path_length = f.length("path_length");
    const json& tags = f.at("tags");
    if (!tags.is_array()) f.fail("\"tags\" is not an array");
    for (const json& t : tags) {
      if (!t.is_string()) f.fail("a tag is not a string");
      if (std::find(kFailureTags.begin(), kFailureTags.end(), t.get<std::string>()) == kFailureTags.end())
        f.fail("unknown tag \"" + t.get<std::string>() + "\"");
      o.tags.push_back(t.get<std::string>());
    }
    if (f.has("oracle_success")) o.oracle_success = f.boolean("oracle_success");
    if (f.has("grounded")) o.grounded = f.boolean("grounded");
    if (f.has("nav_error")) o.nav_error = f.distance("nav_error");
    if (f.has("shortest_to_stop_region")) o.shortest_to_stop_region = f.distance("shortest_to_stop_region");
    if (f.has("shortest_to_goal")) o.shortest_to_goal = f.distance("shortest_to_goal");
    if (f.has("goal_object") && !f.at("goal_object").is_null()) o.goal_object = f.integer("goal_object");
    // the fields say one thing: scoring derives them from one trajectory (engine/metrics.cpp), so a
    // hand edit that contradicts another field would merge into an SR above the OSR
    const auto tagged = [&](const char* t) { return std::find(o.tags.begin(), o.tags.end(), t) != o.tags.end(); };
    if (o.success && f.has("oracle_success") && !o.oracle_success)
      f.fail("\"success\" is true but \"oracle_success\" is false (the final viewpoint is on the trajectory)");
    if (o.grounded && !o.success) f.fail("\"grounded\" is true but \"success\" is false");
    if (tagged("timeout") == o.stopped)
      f.fail(o.stopped ? "\"stopped\" is true but it is tagged \"timeout\"" : "\"stopped\" is false but it is not tagged \"timeout\"");
    // (an object goal can succeed with a wrong-room stop: success is 3 m from a view of the target)
    if (tagged("wrong_room_stop") && !o.stopped) f.fail("tagged \"wrong_room_stop\" but it did not stop");
    out.push_back(std::move(o));
  }
  return out;
}

void save_metrics(const Metrics& m, const std::map<std::string, std::string>& slots, const fs::path& file) {
  auto opt_json = [](const std::optional<double>& v) { return v ? json(*v) : json(); };
  json per_episode = json::object();
  for (const auto& [id, v] : m.prediction_next_room_accuracy_per_episode) per_episode[id] = opt_json(v);
  json confusion = json::object();
  for (const auto& [goal, row] : m.stop_confusion)
    for (const auto& [stop, count] : row) confusion[code_string(goal)][code_string(stop)] = count;
  auto mean_json = [](double v) { return std::isnan(v) ? json() : json(v); };  // null: a mean over no entries
  const json j = {
      {"episodes", m.episodes},
      {"sr", mean_json(m.sr)},
      {"osr", mean_json(m.osr)},
      {"spl", mean_json(m.spl)},
      {"spl_nearest", mean_json(m.spl_nearest)},
      {"rgs", mean_json(m.rgs)},
      {"rgspl", mean_json(m.rgspl)},
      {"nav_error", distance_json(m.nav_error)},
      {"wrong_room_rate", m.wrong_room_rate},
      {"wrong_room_stop_rate", m.wrong_room_stop_rate},
      {"stop_confusion", std::move(confusion)},
      {"tags", m.tags},
      {"slots", slots},
      {"prediction_next_room_accuracy", opt_json(m.prediction_next_room_accuracy)},
      {"prediction_next_room_accuracy_per_episode", std::move(per_episode)},
  };
  sim::write_json_atomically(file, j);
}

MetricsFile load_metrics(const fs::path& file) {
  const json j = read_results_file(file);
  const Fields f(file, j, "metrics");
  MetricsFile out;
  Metrics& m = out.metrics;
  m.episodes = f.integer("episodes");
  auto mean = [&](const char* key) {  // null only for a run of no entries (an empty shard)
    return m.episodes == 0 && f.at(key).is_null() ? std::numeric_limits<double>::quiet_NaN() : f.number(key);
  };
  m.sr = mean("sr");
  m.osr = mean("osr");
  m.spl = mean("spl");
  m.spl_nearest = mean("spl_nearest");
  m.rgs = mean("rgs");
  m.rgspl = mean("rgspl");
  m.nav_error = m.episodes == 0 && f.at("nav_error").is_null() ? std::numeric_limits<double>::quiet_NaN() : f.distance("nav_error");
  m.wrong_room_rate = f.number("wrong_room_rate");
  m.wrong_room_stop_rate = f.number("wrong_room_stop_rate");
  const json& confusion = f.at("stop_confusion");
  if (!confusion.is_object()) f.fail("\"stop_confusion\" is not an object");
  for (const auto& [goal, row] : confusion.items()) {
    if (goal.size() != 1 || !row.is_object()) f.fail("\"stop_confusion\" is not {code: {code: count}}");
    for (const auto& [stop, count] : row.items()) {
      if (stop.size() != 1 || !count.is_number_integer()) f.fail("\"stop_confusion\" is not {code: {code: count}}");
      m.stop_confusion[goal[0]][stop[0]] = count.get<int>();
    }
  }
  const json& tags = f.at("tags");
  if (!tags.is_object()) f.fail("\"tags\" is not an object");
  for (const auto& [tag, count] : tags.items()) {
    if (!count.is_number_integer()) f.fail("tag count \"" + tag + "\" is not an integer");
    m.tags[tag] = count.get<int>();
  }
  const json& slots = f.at("slots");
  if (!slots.is_object()) f.fail("\"slots\" is not an object");
  for (const auto& [slot, impl] : slots.items()) {
    if (!impl.is_string()) f.fail("slot \"" + slot + "\" is not a string");
    out.slots[slot] = impl.get<std::string>();
  }
  if (f.has("prediction_next_room_accuracy") && !f.at("prediction_next_room_accuracy").is_null())
    m.prediction_next_room_accuracy = f.number("prediction_next_room_accuracy");
  if (f.has("prediction_next_room_accuracy_per_episode")) {
    const json& per = f.at("prediction_next_room_accuracy_per_episode");
    if (!per.is_object()) f.fail("\"prediction_next_room_accuracy_per_episode\" is not an object");
    for (const auto& [id, v] : per.items()) {
      if (!v.is_null() && !v.is_number()) f.fail("prediction accuracy of \"" + id + "\" is not a number");
      m.prediction_next_room_accuracy_per_episode[id] = v.is_null() ? std::nullopt : std::optional<double>(v.get<double>());
    }
  }
  return out;
}

}  // namespace toponav::engine
