#include "engine/type_markov.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <queue>

#include "core/atomic_file.h"
#include "core/input_path.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/json_file.h"
#include "sim/region_codes.h"
#include "sim/room_graph.h"

namespace toponav::engine {

std::vector<double> TypeMarkovTable::probabilities(double alpha) const {
  std::vector<bool> seen(30, false);
  for (int c = 0; c < 30; ++c)
    for (int g = 0; g < 30; ++g)
      for (int n = 0; n < 30; ++n)
        if (at(c, g, n) > 0) seen[n] = true;
  std::vector<double> p(counts.size(), 0.0);
  for (int c = 0; c < 30; ++c)
    for (int g = 0; g < 30; ++g) {
      double sum = 0.0;
      for (int n = 0; n < 30; ++n) sum += p[(c * 30 + g) * 30 + n] = at(c, g, n) + (seen[n] ? alpha : 0.0);
      for (int n = 0; n < 30; ++n) p[(c * 30 + g) * 30 + n] = sum > 0 ? p[(c * 30 + g) * 30 + n] / sum : 1.0 / 30;
    }
  return p;
}

void TypeMarkovTable::add(const sim::NavGraph& nav) {
  const sim::RoomGraph g(nav);
  std::vector<int> type;
  std::vector<std::vector<int>> adjacent;
  for (int i = 0; i < g.size(); ++i) {
    type.push_back(sim::region_code_index(g.node(i).code).value_or(sim::kOtherRoomIndex));
    adjacent.push_back(g.neighbours(i));
  }
  add(type, adjacent);
}

void TypeMarkovTable::add(const std::vector<int>& type, const std::vector<std::vector<int>>& adjacent) {
  const int n = static_cast<int>(type.size());
  auto code_of = [&](int i) { return type[static_cast<size_t>(i)]; };
  for (int goal = 0; goal < 30; ++goal) {
    std::vector<int> targets;
    for (int i = 0; i < n; ++i)
      if (code_of(i) == goal) targets.push_back(i);
    if (targets.empty()) continue;
    // BFS hop distances from the nearest room of the goal type
    std::vector<int> dist(n, -1);
    std::queue<int> q;
    for (int t : targets) dist[t] = 0, q.push(t);
    while (!q.empty()) {
      const int u = q.front();
      q.pop();
      for (int v : adjacent[static_cast<size_t>(u)])
        if (dist[v] < 0) dist[v] = dist[u] + 1, q.push(v);
    }
    for (int r = 0; r < n; ++r) {
      if (dist[r] <= 0) continue;  // a goal room itself, or unreachable
      std::vector<int> next;
      for (int v : adjacent[static_cast<size_t>(r)])
        if (dist[v] == dist[r] - 1) next.push_back(v);
      for (int v : next) at(code_of(r), goal, code_of(v)) += 1.0 / next.size();
    }
  }
  ++buildings;
}

void save_type_markov(const TypeMarkovTable& t, const std::filesystem::path& file) {
  nlohmann::json counts = nlohmann::json::object();
  for (int c = 0; c < 30; ++c)
    for (int g = 0; g < 30; ++g)
      for (int n = 0; n < 30; ++n)
        if (t.at(c, g, n) > 0)
          counts[std::string(1, sim::kRegionCodes[c].code)][std::string(1, sim::kRegionCodes[g].code)]
                [std::string(1, sim::kRegionCodes[n].code)] = t.at(c, g, n);
  const nlohmann::json j = {{"format", "toponav-type-markov"}, {"version", 1}, {"source", t.source},
                            {"buildings", t.buildings}, {"counts", counts}};
  toponav::write_file_atomically(file, j.dump(1) + "\n");
}

TypeMarkovTable load_type_markov(const std::filesystem::path& file) {
  toponav::check_input_file(file, "type-Markov table");
  std::ifstream in(file);
  if (!in) throw sim::Error(file.string(), "cannot open (" + toponav::open_failure(file) + ")");
  TypeMarkovTable t;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j.value("format", "") != "toponav-type-markov") throw sim::Error(file.string(), "not a type-Markov table");
    if (j.value("version", 0) != 1) throw sim::Error(file.string(), "unsupported version");
    t.buildings = j.at("buildings").get<int>();
    t.source = j.value("source", "");
    const auto object = [&](const nlohmann::json& v, const std::string& what) -> const nlohmann::json& {
      if (!v.is_object()) throw sim::Error(file.string(), what + " is not an object");
      return v;
    };
    bool any = false;
    for (const auto& [c, byg] : object(j.at("counts"), "\"counts\"").items())
      for (const auto& [g, byn] : object(byg, "\"counts\"." + c).items())
        for (const auto& [n, v] : object(byn, "\"counts\"." + c + "." + g).items()) {
          const auto ci = sim::region_code_index(c), gi = sim::region_code_index(g), ni = sim::region_code_index(n);
          if (!ci || !gi || !ni) throw sim::Error(file.string(), "unknown region code in '" + c + g + n + "'");
          if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
            throw sim::Error(file.string(), "count '" + c + g + n + "' is not a non-negative number");
          // sums of counts must stay exact enough to normalise (1.7e308 overflowed to inf)
          if (v.get<double>() > 1e12) throw sim::Error(file.string(), "count '" + c + g + n + "' is beyond 1e12");
          t.at(*ci, *gi, *ni) = v.get<double>();
          any = any || v.get<double>() > 0;
        }
    if (!any) throw sim::Error(file.string(), "holds no counts (every transition would be a guess)");
  } catch (const nlohmann::json::exception& e) {
    throw sim::Error(file.string(), "malformed table: " + sim::json_problem(e));
  }
  return t;
}

}  // namespace toponav::engine
