#include "engine/agent_spec.h"

#include <sstream>

#include "sim/error.h"

namespace toponav::engine {

AgentSpec AgentSpec::parse(const std::string& spec) {
  AgentSpec a;
  if (spec == "random") {
    a.random = true;
    return a;
  }
  if (spec == "baseline") return a;
  // getline drops a last empty field: "G,P,M," would pass where ",G" is refused
  if (!spec.empty() && spec.back() == ',')
    throw sim::Error("--agent", "unknown slot '' in '" + spec + "' (random | baseline | G, G*, P, P*, P~, M joined by commas)");
  std::stringstream ss(spec);
  std::string tok;
  bool any = false;
  while (std::getline(ss, tok, ',')) {
    while (!tok.empty() && tok.front() == ' ') tok.erase(tok.begin());
    while (!tok.empty() && tok.back() == ' ') tok.pop_back();
    bool* seen = nullptr;
    if (tok == "G" || tok == "G*") {
      seen = &a.subgoal;
      a.subgoal_oracle = tok == "G*";
    } else if (tok == "P" || tok == "P*" || tok == "P~") {
      seen = &a.stop_rule;
      a.perception_oracle = tok == "P*";
      a.perception_noisy = tok == "P~";
    } else if (tok == "M") {
      seen = &a.map_rule;
    } else {
      throw sim::Error("--agent", "unknown slot '" + tok + "' in '" + spec +
                                      "' (random | baseline | G, G*, P, P*, P~, M joined by commas)");
    }
    if (*seen) throw sim::Error("--agent", "slot '" + tok + "' given twice in '" + spec + "'");
    *seen = true;
    any = true;
  }
  if (!any) throw sim::Error("--agent", "empty agent spec");
  return a;
}

std::string AgentSpec::str() const {
  if (random) return "random";
  std::string s;
  auto add = [&](const std::string& t) { s += (s.empty() ? "" : ",") + t; };
  if (subgoal) add(subgoal_oracle ? "G*" : "G");
  if (stop_rule) add(perception_oracle ? "P*" : perception_noisy ? "P~" : "P");
  if (map_rule) add("M");
  return s.empty() ? "baseline" : s;
}

}  // namespace toponav::engine
