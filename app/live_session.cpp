#include "app/live_session.h"

#include "sim/error.h"

namespace toponav::app {

LiveSession::LiveSession(engine::Agent agent, engine::Trace trace_header) : header_(std::move(trace_header)) {
  header_.steps.clear();
  add_branch(std::move(agent), "main");
  branches_.back().trace.steps.clear();
}

int LiveSession::add_branch(engine::Agent agent, const std::string& name) {
  Branch br{name, header_, {}, std::move(agent), -1, 0};
  br.trace.agent = br.agent.config().spec.str();
  branches_.push_back(std::move(br));
  return size() - 1;
}

void LiveSession::push(Branch& br, const std::optional<std::string>& forced) {
  br.before.push_back(br.agent);
  br.trace.steps.push_back(br.agent.step(forced));
  br.trace.stopped = br.agent.stopped();
}

bool LiveSession::step(int b) {
  Branch& br = branches_.at(static_cast<size_t>(b));
  if (br.agent.done()) return false;
  push(br, std::nullopt);
  return true;
}

void LiveSession::run(int b) {
  while (step(b)) {
  }
}

int LiveSession::override_step(int b, int k, const std::string& forced, int continue_steps) {
  const Branch& from = branches_.at(static_cast<size_t>(b));
  if (k < 0 || k >= static_cast<int>(from.before.size())) throw sim::Error("override", "no step " + std::to_string(k));
  Branch br{"override @" + std::to_string(k + 1) + " -> " + (forced.empty() ? "STOP" : forced.substr(0, 8)), from.trace,
            std::vector<engine::Agent>(from.before.begin(), from.before.begin() + k), from.before[static_cast<size_t>(k)], b, k};
  br.trace.steps.resize(static_cast<size_t>(k));
  push(br, forced);  // throws before the branch exists when `forced` is no candidate
  for (int i = 0; (continue_steps < 0 || i < continue_steps) && !br.agent.done(); ++i) push(br, std::nullopt);
  branches_.push_back(std::move(br));
  return size() - 1;
}

}  // namespace toponav::app
