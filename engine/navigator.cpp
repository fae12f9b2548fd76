#include "engine/navigator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/geodesic.h"
#include "sim/region_codes.h"

namespace toponav::engine {
namespace {

/// Vertices of the known map's index space (viewpoint indices seen so far).
int known_size(const KnownMap& m) { return m.positions.empty() ? 0 : m.positions.rbegin()->first + 1; }

/// Distances over the known graph (edges seen from visited viewpoints, both directions).
std::vector<double> known_distances(const KnownMap& m, const std::vector<int>& sources) {
  std::map<int, std::vector<int>> adj;
  for (const auto& [u, nb] : m.neighbours)
    for (int v : nb) {
      adj[u].push_back(v);
      adj[v].push_back(u);
    }
  return dijkstra(known_size(m), sources, [&](int u, const auto& visit) {
           if (auto it = adj.find(u); it != adj.end())
             for (int v : it->second) visit(v, m.distance(u, v));
         }).distance;
}

int code_index(char c) { return sim::region_code_index(c).value_or(sim::kOtherRoomIndex); }

/// Rank of the goal class in a distribution among classes with p > 0 (1 = top); 0 = absent.
int goal_rank(const ClassDistribution& p, int goal) {
  if (p[goal] <= 0) return 0;
  int rank = 1;
  for (size_t k = 0; k < p.size(); ++k)
    if (static_cast<int>(k) != goal && (p[k] > p[goal] || (p[k] == p[goal] && static_cast<int>(k) < goal))) ++rank;
  return rank;
}

}  // namespace

bool KnownMap::has_frontier(int vp) const {
  auto it = neighbours.find(vp);
  if (it == neighbours.end()) return false;
  for (int v : it->second)
    if (!visited(v)) return true;
  return false;
}

void KnownMap::observe(const sim::Observation& o) {
  std::vector<int> known;
  positions[o.viewpoint_index] = o.position;
  for (const sim::Candidate& c : o.candidates) {
    known.push_back(c.index);
    positions[c.index] = c.position;
  }
  neighbours[o.viewpoint_index] = std::move(known);
}

double KnownMap::distance(int a, int b) const { return (positions.at(a) - positions.at(b)).norm(); }

int KnownMap::backtrack_hop(int from) const {
  const ShortestPaths p = dijkstra(
      known_size(*this), {from},
      [&](int u, const auto& visit) {
        if (auto it = neighbours.find(u); it != neighbours.end())
          for (int v : it->second)
            if (visited(v)) visit(v, distance(u, v));
      },
      [&](int u) { return u != from && has_frontier(u); });
  if (p.stopped_at < 0) return -1;
  int hop = p.stopped_at;
  while (p.parent[hop] != from) hop = p.parent[hop];
  return hop;
}

int navigate(StepRecord& rec, const NavigatorInput& in) {
  score_heuristic(rec, in);
  return apply_rules(rec, in);
}

void score_heuristic(StepRecord& rec, const NavigatorInput& in) {
  const NavigatorWeights& w = *in.weights;
  const AgentSpec& spec = *in.spec;
  const int goal = code_index(in.goal);
  const ClassDistribution& room = rec.graph.rooms[rec.room].probs;
  const ClassDistribution subgoal = spec.subgoal ? rec.prediction.subgoal() : ClassDistribution{};

  // Map progress: towards the nearest known room (other than this one) whose most likely type is
  // the goal's. Not the subgoal's: G imagines the next room, one not entered yet, and known rooms
  // of its type pulled the agent back into explored ones (measured on val and MP3D val,
  // docs/prediction.md "In the loop").
  std::vector<int> target_vps;
  for (const RoomNode& r : rec.graph.rooms) {
    if (r.id == rec.room) continue;
    if (argmax_code(r.probs) == in.goal)
      for (int c : r.cameras) target_vps.push_back(rec.graph.cameras[c].viewpoint);
  }
  std::vector<double> to_target;
  if (!target_vps.empty()) to_target = known_distances(*in.map, target_vps);
  auto dist_to_target = [&](int vp) {
    return vp < static_cast<int>(to_target.size()) ? to_target[static_cast<size_t>(vp)]
                                                   : std::numeric_limits<double>::infinity();
  };
  const double d_here = dist_to_target(in.viewpoint);

  for (CandidateRecord& c : rec.candidates) {
    c.visited = in.map->visited(c.index);
    c.progress = 0.0;
    if (std::isfinite(d_here) && std::isfinite(dist_to_target(c.index)) && c.distance > 0)
      c.progress = std::clamp((d_here - dist_to_target(c.index)) / c.distance, -1.0, 1.0);
    c.terms.clear();
    if (spec.random) {  // the random agent perceives nothing: all actions score alike
      c.logit = 0.0;
      continue;
    }
    const double goal_term = w.goal_view * c.view[goal] * (1.0 - room[goal]);
    double s = goal_term;
    c.terms.push_back({"goal in view", goal_term});
    if (!subgoal.empty()) {
      double sub = 0.0;
      for (size_t k = 0; k < subgoal.size(); ++k) {
        s += w.subgoal_view * subgoal[k] * c.view[k];  // into s term by term, as before: the same logits to the bit
        sub += w.subgoal_view * subgoal[k] * c.view[k];
      }
      c.terms.push_back({"subgoal in view", sub});
    }
    const double frontier = c.visited ? 0.0 : w.unvisited;
    s += frontier;
    c.terms.push_back({"frontier", frontier});
    s += w.progress * c.progress;
    c.terms.push_back({"progress", w.progress * c.progress});
    c.logit = s;
  }
  rec.stop_terms.clear();
  if (spec.random) {
    rec.stop_logit = 0.0;
  } else {
    const double in_goal = w.stop_gain * room[goal] * (in.object_goal && !in.goal_object_visible ? 0.0 : 1.0);
    rec.stop_logit = in_goal + w.stop_bias;
    rec.stop_terms = {{"room is the goal type", in_goal}, {"bias", w.stop_bias}};
  }
}

int apply_rules(StepRecord& rec, const NavigatorInput& in, double sample) {
  const AgentSpec& spec = *in.spec;
  const int goal = code_index(in.goal);
  if (spec.stop_rule) {
    const int rank = goal_rank(rec.perception, goal);
    if (rank == 0 || rank > in.top_k) {
      rec.stop_masked = true;
      rec.stop_mask_rule = "P: goal not in top-" + std::to_string(in.top_k);
    }
  }
  if (spec.map_rule) {
    const bool any_unvisited = std::any_of(rec.candidates.begin(), rec.candidates.end(),
                                           [](const CandidateRecord& c) { return !c.visited; });
    if (any_unvisited) {
      for (CandidateRecord& c : rec.candidates)
        if (c.visited) c.masked = true, c.mask_rule = "M: visited";
    } else {
      const int hop = in.map->backtrack_hop(in.viewpoint);
      if (hop >= 0)
        for (CandidateRecord& c : rec.candidates)
          if (c.index != hop) c.masked = true, c.mask_rule = "M: backtrack";
    }
  }
  // Softmax over unmasked actions; the choice is the best unmasked one.
  double top = rec.stop_masked ? -1e300 : rec.stop_logit;
  for (const CandidateRecord& c : rec.candidates)
    if (!c.masked) top = std::max(top, c.logit);
  double sum = rec.stop_masked ? 0.0 : std::exp(rec.stop_logit - top);
  for (const CandidateRecord& c : rec.candidates)
    if (!c.masked) sum += std::exp(c.logit - top);
  int best = -2;
  double best_logit = -1e300;
  for (size_t i = 0; i < rec.candidates.size(); ++i) {
    CandidateRecord& c = rec.candidates[i];
    c.prob = c.masked ? 0.0 : std::exp(c.logit - top) / sum;
    if (!c.masked && c.logit > best_logit) best_logit = c.logit, best = static_cast<int>(i);
  }
  rec.stop_prob = rec.stop_masked ? 0.0 : std::exp(rec.stop_logit - top) / sum;
  if (sample >= 0.0) {  // student forcing: an action drawn from the probabilities
    double r = sample;
    for (size_t i = 0; i < rec.candidates.size(); ++i) {
      if (!rec.candidates[i].masked && r < rec.candidates[i].prob) return static_cast<int>(i);
      r -= rec.candidates[i].prob;
    }
    if (!rec.stop_masked) return -1;
  }
  if (!rec.stop_masked && (best == -2 || rec.stop_logit > best_logit)) best = -1;
  if (best == -2) best = -1;  // everything masked (no candidates): STOP is the only way out
  return best;
}

}  // namespace toponav::engine
