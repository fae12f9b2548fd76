#include "engine/results_csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "core/input_path.h"
#include "engine/geodesic.h"
#include "sim/error.h"

namespace toponav::engine {
namespace fs = std::filesystem;

const std::vector<std::string> kOutcomeColumns = {
    "instr_id",  "success", "oracle_success", "stopped",    "stop_viewpoint",          "stop_region",
    "stop_type", "goal",    "goal_object",    "steps",      "path_length",             "shortest_to_stop_region",
    "shortest_to_goal",     "nav_error",      "grounded",   "spl_term",                "tags"};

namespace {

std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string code(char c) { return std::string(1, c ? c : '-'); }

std::string row(const std::vector<std::string>& fields) {
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    line += quoted(fields[i]);  // appended, not "," + field: GCC 12 warns falsely (-Wrestrict) on the temporary
  }
  return line + "\n";
}

/// Field access for one parsed row; problems name the file and line.
struct Row {
  const std::string& file;
  int line;
  const std::vector<std::string>& f;
  const std::vector<std::string>* names = &kOutcomeColumns;  //!< what each field is called in messages
  [[noreturn]] void fail(const std::string& what) const {
    throw sim::Error(file, "line " + std::to_string(line) + ": " + what);
  }
  double num(size_t i, bool empty_is_unreachable = false) const {
    if (f[i].empty()) {
      if (empty_is_unreachable) return kUnreachable;
      fail("\"" + (i < names->size() ? (*names)[i] : std::string("value")) + "\" is empty");
    }
    double v = 0;
    const auto r = std::from_chars(f[i].data(), f[i].data() + f[i].size(), v);
    if (r.ec != std::errc() || r.ptr != f[i].data() + f[i].size() || !std::isfinite(v))
      fail("\"" + f[i] + "\" is not a finite number");
    return v;
  }
  int integer(size_t i) const {
    int v = 0;
    const auto r = std::from_chars(f[i].data(), f[i].data() + f[i].size(), v);
    if (f[i].empty() || r.ec != std::errc() || r.ptr != f[i].data() + f[i].size())
      fail("\"" + f[i] + "\" is not an integer");
    return v;
  }
  bool boolean(size_t i) const {
    if (f[i] != "0" && f[i] != "1") fail("\"" + f[i] + "\" is not 0 or 1");
    return f[i] == "1";
  }
  char letter(size_t i) const {
    if (f[i].size() != 1) fail("\"" + f[i] + "\" is not a one-letter code");
    return f[i] == "-" ? 0 : f[i][0];
  }
};

std::string read_text(const fs::path& file) {
  toponav::check_input_file(file, "CSV file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw sim::Error(file.string(), "cannot be read (" + toponav::open_failure(file) + ")");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<std::vector<std::string>> parse_csv(const std::string& text, const std::string& where) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> fields;
  std::string field;
  int line = 1, row_line = 1;
  bool in_quotes = false, was_quoted = false, any = false;
  auto end_field = [&] {
    fields.push_back(std::move(field));
    field.clear();
    was_quoted = false;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
        else in_quotes = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"') {
      if (!field.empty() || was_quoted) throw sim::Error(where, "line " + std::to_string(line) + ": stray quote");
      in_quotes = was_quoted = any = true;
    } else if (c == ',') {
      end_field();
      any = true;
    } else if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') {
      continue;
    } else if (c == '\n') {
      if (any || !field.empty()) end_field(), rows.push_back(std::move(fields));
      fields.clear();
      any = false;
      row_line = ++line;
    } else {
      if (was_quoted) throw sim::Error(where, "line " + std::to_string(line) + ": text after a closing quote");
      field += c;
      any = true;
    }
  }
  if (in_quotes) throw sim::Error(where, "line " + std::to_string(row_line) + ": unterminated quote");
  if (any || !field.empty()) end_field(), rows.push_back(std::move(fields));
  return rows;
}

void save_outcomes_csv(const std::vector<Outcome>& outcomes, const fs::path& file) {
  std::string text = row(kOutcomeColumns);
  for (const Outcome& o : outcomes) {
    std::string tags;
    for (const std::string& t : o.tags) tags += (tags.empty() ? "" : ";") + t;
    text += row({o.instr_id, o.success ? "1" : "0", o.oracle_success ? "1" : "0", o.stopped ? "1" : "0",
                 o.stop_viewpoint, std::to_string(o.stop_region), code(o.stop_type), code(o.goal),
                 o.goal_object ? std::to_string(*o.goal_object) : "", std::to_string(o.steps), number(o.path_length),
                 number(o.shortest_to_stop_region), number(o.shortest_to_goal), number(o.nav_error),
                 o.grounded ? "1" : "0", number(spl_term(o.success, o.shortest_to_stop_region, o.path_length)), tags});
  }
  toponav::write_file_atomically(file, text);
}

std::vector<Outcome> load_outcomes_csv(const fs::path& file) {
  const std::string where = file.string();
  const auto rows = parse_csv(read_text(file), where);
  if (rows.empty() || rows[0] != kOutcomeColumns) throw sim::Error(where, "line 1: not the outcomes.csv header");
  std::vector<Outcome> out;
  for (size_t r = 1; r < rows.size(); ++r) {
    const Row f{where, static_cast<int>(r + 1), rows[r]};
    if (rows[r].size() != kOutcomeColumns.size())
      f.fail(std::to_string(rows[r].size()) + " fields (the header has " + std::to_string(kOutcomeColumns.size()) + ")");
    Outcome o;
    o.instr_id = rows[r][0];
    o.success = f.boolean(1), o.oracle_success = f.boolean(2), o.stopped = f.boolean(3);
    o.stop_viewpoint = rows[r][4];
    o.stop_region = f.integer(5);
    o.stop_type = f.letter(6), o.goal = f.letter(7);
    if (!rows[r][8].empty()) o.goal_object = f.integer(8);
    o.steps = f.integer(9);
    o.path_length = f.num(10);
    o.shortest_to_stop_region = f.num(11, true), o.shortest_to_goal = f.num(12, true), o.nav_error = f.num(13, true);
    o.grounded = f.boolean(14);
    std::stringstream tags(rows[r][16]);
    for (std::string t; std::getline(tags, t, ';');) o.tags.push_back(t);
    out.push_back(std::move(o));
  }
  return out;
}

void save_metrics_csv(const Metrics& m, const std::map<std::string, std::string>& slots, const fs::path& file) {
  std::string text = row({"metric", "value"});
  auto put = [&](const std::string& k, const std::string& v) { text += row({k, v}); };
  put("episodes", std::to_string(m.episodes));
  put("sr", number(m.sr)), put("osr", number(m.osr)), put("spl", number(m.spl));
  put("spl_nearest", number(m.spl_nearest)), put("rgs", number(m.rgs)), put("rgspl", number(m.rgspl));
  put("nav_error", number(m.nav_error));
  put("wrong_room_rate", number(m.wrong_room_rate)), put("wrong_room_stop_rate", number(m.wrong_room_stop_rate));
  put("prediction_next_room_accuracy", m.prediction_next_room_accuracy ? number(*m.prediction_next_room_accuracy) : "");
  for (const auto& [tag, n] : m.tags) put("tags." + tag, std::to_string(n));
  for (const auto& [goal, stops] : m.stop_confusion)
    for (const auto& [stop, n] : stops) put("stop_confusion." + code(goal) + "." + code(stop), std::to_string(n));
  for (const auto& [slot, impl] : slots) put("slots." + slot, impl);
  toponav::write_file_atomically(file, text);
}

MetricsFile load_metrics_csv(const fs::path& file) {
  const std::string where = file.string();
  const auto rows = parse_csv(read_text(file), where);
  if (rows.empty() || rows[0] != std::vector<std::string>{"metric", "value"})
    throw sim::Error(where, "line 1: not the metrics.csv header");
  MetricsFile mf;
  Metrics& m = mf.metrics;
  const std::map<std::string, double*> numbers = {
      {"sr", &m.sr},   {"osr", &m.osr},       {"spl", &m.spl}, {"spl_nearest", &m.spl_nearest}, {"rgs", &m.rgs},
      {"rgspl", &m.rgspl}, {"nav_error", &m.nav_error}, {"wrong_room_rate", &m.wrong_room_rate},
      {"wrong_room_stop_rate", &m.wrong_room_stop_rate}};
  for (size_t r = 1; r < rows.size(); ++r) {
    const Row f{where, static_cast<int>(r + 1), rows[r]};
    if (rows[r].size() != 2) f.fail("not a metric,value row");
    const std::string& key = rows[r][0];
    const std::vector<std::string> one{rows[r][1]}, name{key};
    const Row v{where, static_cast<int>(r + 1), one, &name};
    auto integer = [&] {
      int n = 0;
      const std::string& s = rows[r][1];
      const auto res = std::from_chars(s.data(), s.data() + s.size(), n);
      if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) f.fail("\"" + s + "\" is not a count");
      return n;
    };
    if (key == "episodes") {
      m.episodes = integer();
    } else if (auto it = numbers.find(key); it != numbers.end()) {
      if (m.episodes == 0 && rows[r][1].empty()) *it->second = std::numeric_limits<double>::quiet_NaN();  // no entries: no mean
      else if (key == "nav_error" && rows[r][1].empty()) *it->second = kUnreachable;
      else *it->second = v.num(0);
    } else if (key == "prediction_next_room_accuracy") {
      if (!rows[r][1].empty()) m.prediction_next_room_accuracy = v.num(0);
    } else if (key.rfind("tags.", 0) == 0) {
      m.tags[key.substr(5)] = integer();
    } else if (key.rfind("stop_confusion.", 0) == 0 && key.size() == 18 && key[16] == '.') {
      m.stop_confusion[key[15]][key[17]] = integer();  // '-' stays '-', as in Metrics
    } else if (key.rfind("slots.", 0) == 0) {
      mf.slots[key.substr(6)] = rows[r][1];
    } else {
      f.fail("unknown metric \"" + key + "\"");
    }
  }
  return mf;
}

}  // namespace toponav::engine
