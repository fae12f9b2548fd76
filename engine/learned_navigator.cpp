#include "engine/learned_navigator.h"


#include "core/error.h"
#include "engine/navigator_features.h"
#include "models/weights_io.h"
#include "sim/region_codes.h"

namespace toponav::engine {

LearnedNavigator load_learned_navigator(const std::filesystem::path& file) {
  auto net = std::make_shared<const models::NavigatorNet>(models::NavigatorNet::load(file));
  const models::NavigatorConfig want = navigator_config(net->config().graph), c = net->config();
  if (c.classes != want.classes || c.node_dim != want.node_dim || c.candidate_dim != want.candidate_dim ||
      c.current_dim != want.current_dim || c.previous_dim != want.previous_dim)
    throw toponav::Error(file.string(), "a navigator whose input rows are not this build's (engine/navigator_features.h)");
  return {net, std::string("learned navigator (") + (c.graph ? "graph" : "no graph: Baseline") +
                   (c.residual ? ", residual on the heuristic" : "") + ", " + models::weights_label(file) + ")"};
}

void score_learned(StepRecord& rec, const NavigatorInput& in, const models::NavigatorNet& net, LearnedNavigatorState& state,
                   int max_steps) {
  const int goal = sim::region_code_index(in.goal).value_or(sim::kOtherRoomIndex);
  if (!state.started) {
    state.lstm = net.initial(goal);
    state.previous = previous_row(nullptr, false);
    state.started = true;
  }
  const ClassDistribution subgoal = in.spec->subgoal ? rec.prediction.subgoal() : ClassDistribution{};
  const ClassDistribution& room = rec.graph.rooms[static_cast<size_t>(rec.room)].probs;
  NavigatorRows rows(goal, subgoal);
  if (net.config().graph) {
    for (const RoomNode& r : rec.graph.rooms)
      rows.add_node(r.probs, r.id == rec.room, static_cast<int>(r.cameras.size()), false, 1.0);
    for (size_t k = 0; k < rec.prediction.nodes.size(); ++k)
      rows.add_node(rec.prediction.nodes[k].probs, false, 0, true, rec.prediction.edge_probs[k + 1][k]);
  }
  for (const CandidateRecord& c : rec.candidates) {
    const auto v = in.map->visits.find(c.index);
    rows.add_candidate(c.view, v == in.map->visits.end() ? 0 : v->second, false, c.distance, c.progress);
  }
  const auto here = in.map->visits.find(in.viewpoint);
  rows.add_candidate(room, here == in.map->visits.end() ? 1 : here->second, true);
  models::NavigatorStep step = rows.finish(room, rec.step, max_steps, state.previous);
  if (net.config().residual) {  // the scores on the record so far (the heuristic's) are what it corrects
    for (const CandidateRecord& c : rec.candidates) step.prior.push_back(static_cast<float>(c.logit));
    step.prior.push_back(static_cast<float>(rec.stop_logit));
  }
  state.logits = net.step(step, state.lstm);
  const std::vector<float>& l = state.logits->value.data;
  // the terms: the network's logit, or for the residual net the heuristic's score it corrects and the correction
  auto split = [&](double logit, double prior, std::vector<std::pair<std::string, double>>& terms) {
    if (net.config().residual) terms = {{"heuristic", prior}, {"correction", logit - prior}};
    else terms = {{"network", logit}};
  };
  for (size_t i = 0; i < rec.candidates.size(); ++i) {
    const double prior = rec.candidates[i].logit;
    rec.candidates[i].logit = static_cast<double>(l[i]);
    split(rec.candidates[i].logit, prior, rec.candidates[i].terms);
  }
  const double stop_prior = rec.stop_logit;
  rec.stop_logit = static_cast<double>(l.back());
  split(rec.stop_logit, stop_prior, rec.stop_terms);
}

void remember_action(LearnedNavigatorState& state, const StepRecord& rec) {
  state.previous = rec.chosen < 0 ? previous_row(nullptr, false)
                                  : previous_row(&rec.candidates[static_cast<size_t>(rec.chosen)].view, true);
}

}  // namespace toponav::engine
