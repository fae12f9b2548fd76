#include "app/debugger/live_session.h"

#include "app/learned_models.h"
#include "app/resources.h"
#include "engine/type_markov.h"
#include "sim/error.h"

namespace toponav::app {
namespace {

/// The window renders display panoramas itself (StepImages, at the trace's size), so the
/// simulator renders only what the agent's perception needs.
engine::Agent make_agent(std::shared_ptr<const sim::Building> building, const engine::Episode& episode,
                         size_t instruction, const engine::AgentConfig& cfg) {
  engine::AgentModules modules = shipped_modules(cfg.spec);
  const sim::Simulator world(std::move(building), engine::agent_simulator_config(cfg.spec, modules));
  return engine::Agent(world, engine::GroundTruth::of(world), episode, instruction, cfg, std::move(modules));
}

}  // namespace

engine::Agent agent_for_trace(const engine::Trace& trace, std::shared_ptr<const sim::Building> building) {
  if (!building) throw sim::Error(trace.instr_id, "building " + trace.building + " not found (pass --buildings DIR)");
  size_t instruction = 0;
  while (instruction < std::max<size_t>(1, trace.episode.instructions.size()) &&
         trace.episode.instr_id(instruction) != trace.instr_id)
    ++instruction;
  if (trace.episode.instr_id(instruction) != trace.instr_id)
    throw sim::Error(trace.instr_id, "the trace's episode has no instruction of this instr_id");
  engine::AgentConfig cfg;
  cfg.spec = engine::AgentSpec::parse(trace.agent);
  cfg.max_steps = trace.max_steps;
  cfg.top_k = trace.top_k;
  cfg.view_evidence = trace.view_evidence;
  cfg.seed = trace.seed;
  cfg.pano_width = trace.pano_width;
  cfg.pano_height = trace.pano_height;
  return make_agent(std::move(building), trace.episode, instruction, cfg);
}

engine::Agent live_agent(std::shared_ptr<const sim::Building> building, const engine::Episode& episode,
                         const std::string& spec, int max_steps, int top_k) {
  engine::AgentConfig cfg;
  cfg.spec = engine::AgentSpec::parse(spec);
  cfg.max_steps = max_steps;
  cfg.top_k = top_k;
  return make_agent(std::move(building), episode, 0, cfg);
}

LiveSession LiveSession::from_trace(engine::Agent agent, const engine::Trace& trace) {
  LiveSession s(std::move(agent), trace);
  Branch& br = s.branches_.front();
  br.trace = trace;
  br.name = "replay";
  for (size_t i = 0; i < trace.steps.size(); ++i) {
    const engine::StepRecord& want = trace.steps[i];
    if (br.agent.done())
      throw sim::Error(trace.instr_id, "trace does not replay: the agent is done after " + std::to_string(i) + " of " +
                                           std::to_string(trace.steps.size()) + " steps");
    br.before.push_back(br.agent);
    s.rerun_.push_back(br.agent.step(want.forced ? std::optional<std::string>(want.chosen_viewpoint()) : std::nullopt));
    const engine::StepRecord& got = s.rerun_.back();
    if (got.viewpoint != want.viewpoint || got.chosen_viewpoint() != want.chosen_viewpoint())
      throw sim::Error(trace.instr_id, "trace does not replay at step " + std::to_string(i) + ": the re-run agent at " +
                                           got.viewpoint + " chose '" + got.chosen_viewpoint() + "', the trace has '" +
                                           want.chosen_viewpoint() + "' at " + want.viewpoint +
                                           " (recorded with other resources or code?)");
  }
  return s;
}

LiveSession::LiveSession(engine::Agent agent, engine::Trace trace_header) : header_(std::move(trace_header)) {
  header_.steps.clear();
  add_branch(std::move(agent), "main");
  branches_.back().trace.steps.clear();
}

int LiveSession::add_branch(engine::Agent agent, const std::string& name) {
  Branch br{name, header_, {}, std::move(agent), -1, 0};
  // the branch's own agent, not the header's (a re-run may use another spec, steps or top-k)
  const engine::AgentConfig& cfg = br.agent.config();
  br.trace.agent = cfg.spec.str();
  br.trace.slots = br.agent.modules().slot_names(cfg.spec);
  br.trace.max_steps = cfg.max_steps;
  br.trace.top_k = cfg.top_k;
  br.trace.view_evidence = cfg.view_evidence;
  br.trace.seed = cfg.seed;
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
