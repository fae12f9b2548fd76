#include "engine/episode.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/input_path.h"
#include "engine/instruction.h"
#include "sim/bounds.h"
#include "sim/error.h"
#include "sim/json_file.h"
#include "sim/region_codes.h"

namespace toponav::engine {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// One-line problems about one episode: "episode 3 (path_id 12): ..."
class EpisodeReader {
 public:
  EpisodeReader(const fs::path& file, size_t index, const json& j) : file_(file), j_(j) {
    where_ = "episode " + std::to_string(index);
  }

  [[noreturn]] void fail(const std::string& problem) const { throw sim::Error(file_.string(), where_ + ": " + problem); }

  const json& field(const char* name) const {
    auto it = j_.find(name);
    if (it == j_.end()) fail(std::string("lacks '") + name + "'");
    return *it;
  }

  std::string string(const char* name) const {
    const json& v = field(name);
    if (!v.is_string()) fail(std::string("'") + name + "' is not a string");
    return v.get<std::string>();
  }

  std::vector<std::string> strings(const char* name) const {
    const json& v = field(name);
    if (!v.is_array()) fail(std::string("'") + name + "' is not an array");
    std::vector<std::string> out;
    for (const json& s : v) {
      if (!s.is_string()) fail(std::string("'") + name + "' holds a non-string");
      out.push_back(s.get<std::string>());
    }
    return out;
  }

  void name_episode(const std::string& key) { where_ += " (" + key + ")"; }

 private:
  fs::path file_;
  const json& j_;
  std::string where_;
};

Episode read_episode(const fs::path& file, size_t index, const json& j) {
  EpisodeReader r(file, index, j);
  if (!j.is_object()) r.fail("is not an object");
  Episode e;
  const json& pid = r.field("path_id");
  if (pid.is_number_integer()) {
    if (pid.is_number_unsigned() && pid.get<uint64_t>() > static_cast<uint64_t>(INT64_MAX))
      r.fail("'path_id' " + pid.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + " is out of range");
    e.path_id = std::to_string(pid.get<int64_t>());
    e.path_id_is_number = true;
  } else if (pid.is_string() && !pid.get<std::string>().empty()) {
    e.path_id = pid.get<std::string>();
  } else {
    r.fail("'path_id' is neither an integer nor a non-empty string");
  }
  const auto control = [](const std::string& t) {
    return std::any_of(t.begin(), t.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
  };
  if (control(e.path_id)) r.fail("'path_id' holds a control character");  // a NUL cut trace file names short
  r.name_episode("path_id " + e.path_id);
  if (j.contains("id")) e.id = r.string("id");
  if (control(e.id)) r.fail("'id' holds a control character");
  e.scan = r.string("scan");
  if (e.scan.empty()) r.fail("'scan' is empty");
  // a building folder's name under --buildings, never a path out of it
  if (e.scan == "." || e.scan == ".." || e.scan.find_first_of("/\\") != std::string::npos || control(e.scan))
    r.fail("'scan' \"" + e.scan + "\" is not a building folder's name");
  e.path = r.strings("path");
  if (e.path.empty()) r.fail("'path' is empty");
  for (const std::string& v : e.path)
    if (v.empty()) r.fail("'path' holds an empty viewpoint id");
  const json& heading = r.field("heading");
  if (!heading.is_number() || !std::isfinite(heading.get<double>())) r.fail("'heading' is not a finite number");
  if (std::abs(heading.get<double>()) > sim::kMaxAngle) r.fail("'heading' is beyond 1e6 radians");
  e.heading = heading.get<double>();
  e.instructions = r.strings("instructions");
  if (e.instructions.empty()) r.fail("'instructions' is empty");
  if (j.contains("objId")) {
    const json& o = j["objId"];
    if (!o.is_number_integer() || o.get<int64_t>() < 0 || o.get<int64_t>() > INT32_MAX ||
        (o.is_number_unsigned() && o.get<uint64_t>() > static_cast<uint64_t>(INT32_MAX)))
      r.fail("'objId' is not an object id (an integer 0 .. " + std::to_string(INT32_MAX) + ")");
    e.obj_id = o.get<int>();
  }
  if (j.contains("goal_object_class")) e.goal_object_class = r.string("goal_object_class");
  if (j.contains("goal_region_label")) {
    const std::string code = r.string("goal_region_label");
    if (!sim::region_code_index(code)) r.fail("unknown region code '" + code + "' in 'goal_region_label'");
    e.goal_region_label = code[0];
  } else {
    // REVERIE / R2R: the goal is only in the words. The first instruction that names a room
    // decides; annotators of one path name the same room.
    for (const std::string& text : e.instructions) {
      const InstructionGoal g = parse_instruction(text);
      if (e.obj_id && e.goal_object_class.empty()) e.goal_object_class = g.object;
      if (g.room) {
        e.goal_region_label = g.room;
        break;
      }
    }
  }
  return e;
}

std::string read_text(const fs::path& file) {
  toponav::check_input_file(file, "episodes file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw sim::Error(file.string(), "cannot be read (" + toponav::open_failure(file) + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string trace_file_name(const std::string& instr_id) {
  std::string s = instr_id;
  for (char& c : s)
    if (c == '/' || c == '\\') c = '_';
  return s + ".json";
}

std::vector<Episode> load_episodes(const fs::path& file) {
  const std::string text = read_text(file);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& ex) {  // parse errors and out-of-range numbers
    throw sim::Error(file.string(), "malformed JSON: " + sim::json_problem(ex));
  }
  if (!j.is_array()) throw sim::Error(file.string(), "is not a JSON array of episodes");
  if (j.empty()) throw sim::Error(file.string(), "holds no episodes (an empty array)");  // it scored "SR 0.0" over nothing
  std::vector<Episode> out;
  out.reserve(j.size());
  std::set<std::string> seen_ids, seen_path_ids;
  std::map<std::string, std::string> trace_of;  // trace file name → the instr_id that has it
  for (size_t i = 0; i < j.size(); ++i) {
    Episode e = read_episode(file, i, j[i]);
    const bool fresh = e.id.empty() ? seen_path_ids.insert(e.path_id).second : seen_ids.insert(e.id).second;
    if (!fresh)
      throw sim::Error(file.string(), "episode " + std::to_string(i) + ": duplicate " +
                                          (e.id.empty() ? "path_id " + e.path_id : "id '" + e.id + "'"));
    // two ids that differ only in '/' against '_' would share one trace file, one run's traces lost
    for (size_t k = 0; k < e.instructions.size(); ++k) {
      if (e.instr_id(k).size() > kMaxInstrIdBytes)
        throw sim::Error(file.string(), "episode " + std::to_string(i) + ": instr_id is " + std::to_string(e.instr_id(k).size()) + " bytes; files are named after it, so at most " +
                                            std::to_string(kMaxInstrIdBytes));
      // a hidden file name ("._0.json") is what toponav's staging names look like, and no output
      // layout's pattern matches it, so a rerun would take the run's own files for a user's
      if (e.instr_id(k).front() == '.')
        throw sim::Error(file.string(), "episode " + std::to_string(i) + ": instr_id \"" + e.instr_id(k) +
                                            "\" starts with '.'; files are named after it, and would be hidden");
      const auto [at, added] = trace_of.emplace(trace_file_name(e.instr_id(k)), e.instr_id(k));
      if (!added)
        throw sim::Error(file.string(), "episode " + std::to_string(i) + ": instr_id \"" + e.instr_id(k) +
                                            "\" and \"" + at->second + "\" would share the trace file " + at->first);
    }
    out.push_back(std::move(e));
  }
  return out;
}

namespace {

nlohmann::ordered_json to_json(const Episode& e) {
  nlohmann::ordered_json j;
  j["scan"] = e.scan;
  if (e.path_id_is_number) {
    try {
      size_t used = 0;
      const long long v = std::stoll(e.path_id, &used);
      if (used == e.path_id.size()) j["path_id"] = v;
    } catch (const std::exception&) {
    }
  }
  if (!j.contains("path_id")) j["path_id"] = e.path_id;
  if (!e.id.empty()) j["id"] = e.id;
  j["path"] = e.path;
  j["heading"] = e.heading;
  j["instructions"] = e.instructions;
  if (e.goal_region_label) j["goal_region_label"] = std::string(1, e.goal_region_label);
  if (e.obj_id) j["objId"] = *e.obj_id;
  if (!e.goal_object_class.empty()) j["goal_object_class"] = e.goal_object_class;
  return j;
}

}  // namespace

void save_episodes(const std::vector<Episode>& episodes, const fs::path& file) {
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const Episode& e : episodes) arr.push_back(to_json(e));
  const std::string text = arr.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";

  // An episodes file goes into an existing folder (a typo in --out must not grow new folders).
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (!fs::is_directory(dir)) throw sim::Error(file.string(), "folder " + dir.string() + " does not exist");
  toponav::write_file_atomically(file, text);
}

}  // namespace toponav::engine
