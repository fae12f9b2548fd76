#include "engine/room_navigation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "engine/geodesic.h"
#include "models/losses.h"
#include "models/ops.h"
#include "models/optim.h"
#include "sim/region_codes.h"
#include "sim/rng.h"

namespace toponav::engine {
namespace {

constexpr int N = sim::kNumRegionCodes;

std::vector<int> bfs_hops(const PredictorGraph& g, const std::vector<int>& sources) {
  const ShortestPaths p = dijkstra(g.size(), sources, [&](int u, auto&& visit) {
    for (int v : g.adjacent[static_cast<size_t>(u)]) visit(v, 1.0);
  });
  std::vector<int> d;
  for (double x : p.distance) d.push_back(std::isfinite(x) ? static_cast<int>(x) : -1);
  return d;
}

ClassDistribution one_hot_index(int k) {
  ClassDistribution d(N, 0.0);
  d[static_cast<size_t>(k)] = 1.0;
  return d;
}

int argmax_index(const ClassDistribution& p) {
  return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
}

class RandomRoomPolicy final : public RoomPolicy {
 public:
  explicit RandomRoomPolicy(uint64_t seed) : rng_(seed) {}
  std::vector<double> scores(const RoomView& v) override {
    std::vector<double> s(v.candidates.size() + 1);
    for (double& x : s) x = rng_.uniform();
    return s;
  }

 private:
  sim::Rng rng_;
};

class PriorRoomPolicy final : public RoomPolicy {
 public:
  explicit PriorRoomPolicy(std::shared_ptr<const TypePrior> prior) : prior_(std::move(prior)) {}
  std::vector<double> scores(const RoomView& v) override { return prior_room_scores(*prior_, v); }

 private:
  std::shared_ptr<const TypePrior> prior_;
};

/// M at room level: which candidates (adjacent rooms, by index) are masked.
std::vector<bool> map_mask(const PredictorGraph& g, int cur, const std::vector<int>& visits) {
  const auto& nb = g.adjacent[static_cast<size_t>(cur)];
  std::vector<bool> masked(nb.size(), false);
  const bool any_unvisited = std::any_of(nb.begin(), nb.end(), [&](int v) { return visits[static_cast<size_t>(v)] == 0; });
  if (any_unvisited) {
    for (size_t i = 0; i < nb.size(); ++i) masked[i] = visits[static_cast<size_t>(nb[i])] > 0;
    return masked;
  }
  // Nearest entered room (other than this one) with an unvisited neighbour, over entered rooms.
  auto frontier = [&](int u) {
    for (int v : g.adjacent[static_cast<size_t>(u)])
      if (visits[static_cast<size_t>(v)] == 0) return true;
    return false;
  };
  const ShortestPaths p = dijkstra(
      g.size(), {cur},
      [&](int u, auto&& visit) {
        for (int v : g.adjacent[static_cast<size_t>(u)])
          if (visits[static_cast<size_t>(v)] > 0) visit(v, 1.0);
      },
      [&](int u) { return u != cur && frontier(u); });
  if (p.stopped_at < 0) return masked;
  int hop = p.stopped_at;
  while (p.parent[static_cast<size_t>(hop)] != cur) hop = p.parent[static_cast<size_t>(hop)];
  for (size_t i = 0; i < nb.size(); ++i) masked[i] = nb[i] != hop;
  return masked;
}

/// Whether `goal` is among the k most likely classes with p > 0 (ties: lower index first).
bool goal_in_top_k(const ClassDistribution& p, int goal, int k) {
  if (p[static_cast<size_t>(goal)] <= 0) return false;
  int rank = 1;
  for (size_t i = 0; i < p.size(); ++i)
    if (static_cast<int>(i) != goal && (p[i] > p[static_cast<size_t>(goal)] || (p[i] == p[static_cast<size_t>(goal)] && static_cast<int>(i) < goal))) ++rank;
  return rank <= k;
}

}  // namespace

std::vector<int> hops_to_type(const PredictorGraph& g, int goal) {
  std::vector<int> src;
  for (int r = 0; r < g.size(); ++r)
    if (g.type[static_cast<size_t>(r)] == goal) src.push_back(r);
  if (src.empty()) return std::vector<int>(static_cast<size_t>(g.size()), -1);
  return bfs_hops(g, src);
}

std::vector<RoomEpisode> room_episodes(const std::vector<PredictorGraph>& graphs) {
  std::vector<RoomEpisode> out;
  for (size_t gi = 0; gi < graphs.size(); ++gi) {
    const PredictorGraph& g = graphs[gi];
    for (int s = 0; s < g.size(); ++s) {
      const std::vector<int> d = bfs_hops(g, {s});
      std::vector<bool> present(N, false);
      for (int r = 0; r < g.size(); ++r)
        if (d[static_cast<size_t>(r)] >= 0) present[static_cast<size_t>(g.type[static_cast<size_t>(r)])] = true;
      for (int t = 0; t < N; ++t)
        if (present[static_cast<size_t>(t)] && t != g.type[static_cast<size_t>(s)])
          out.push_back({static_cast<int>(gi), s, t});
    }
  }
  return out;
}

TypePrior count_type_prior(const std::vector<PredictorGraph>& graphs) {
  TypePrior sum(N, std::vector<double>(N, 0.0)), count(N, std::vector<double>(N, 0.0));
  for (const PredictorGraph& g : graphs)
    for (int t = 0; t < N; ++t) {
      const std::vector<int> d = hops_to_type(g, t);
      for (int r = 0; r < g.size(); ++r)
        if (d[static_cast<size_t>(r)] >= 0) {
          const size_t a = static_cast<size_t>(g.type[static_cast<size_t>(r)]);
          sum[a][static_cast<size_t>(t)] += 1.0 / (1.0 + d[static_cast<size_t>(r)]);
          count[a][static_cast<size_t>(t)] += 1.0;
        }
    }
  for (int a = 0; a < N; ++a)
    for (int t = 0; t < N; ++t)
      if (count[static_cast<size_t>(a)][static_cast<size_t>(t)] > 0) sum[static_cast<size_t>(a)][static_cast<size_t>(t)] /= count[static_cast<size_t>(a)][static_cast<size_t>(t)];
  return sum;
}

std::vector<double> prior_room_scores(const TypePrior& prior, const RoomView& v) {
  std::vector<double> s;
  for (const ClassDistribution& c : v.candidates)
    s.push_back(prior[static_cast<size_t>(argmax_index(c))][static_cast<size_t>(v.goal)]);  // in [0, 1]
  s.push_back(argmax_index(v.current) == v.goal ? 2.0 : -2.0);
  return s;
}

std::unique_ptr<RoomPolicy> make_random_room_policy(uint64_t seed) { return std::make_unique<RandomRoomPolicy>(seed); }
std::unique_ptr<RoomPolicy> make_prior_room_policy(std::shared_ptr<const TypePrior> prior) {
  return std::make_unique<PriorRoomPolicy>(std::move(prior));
}

void LearnedRoomPolicy::begin(int goal) {
  state_ = net_.initial(goal);
  logits_.clear();
}

std::vector<double> LearnedRoomPolicy::scores(const RoomView& v) {
  const ClassDistribution subgoal = v.prediction ? v.prediction->subgoal() : ClassDistribution{};
  NavigatorRows rows(v.goal, subgoal);
  if (net_.config().graph) {
    for (size_t i = 0; i < v.known->rooms.size(); ++i)
      rows.add_node(v.known->rooms[i].probs, static_cast<int>(i) == v.known_current, v.known_visits[i], false, 1.0);
    if (v.prediction)
      for (size_t k = 0; k < v.prediction->nodes.size(); ++k)
        rows.add_node(v.prediction->nodes[k].probs, false, 0, true, v.prediction->edge_probs[k + 1][k]);
  }
  for (size_t i = 0; i < v.candidates.size(); ++i) rows.add_candidate(v.candidates[i], v.candidate_visits[i], false);
  rows.add_candidate(v.current, v.current_visits, true);
  models::NavigatorStep step = rows.finish(v.current, v.step, v.max_steps, v.previous);
  if (net_.config().residual) {
    if (!prior_) throw toponav::Error("room navigator", "a residual navigator needs the type prior it corrects");
    for (double x : prior_room_scores(*prior_, v)) step.prior.push_back(static_cast<float>(x));
  }
  const models::Var l = net_.step(step, state_);
  if (keep_) logits_.push_back(l);
  std::vector<double> s;
  for (float x : l->value.data) s.push_back(static_cast<double>(x));
  return s;
}

RoomRun run_room_episode(const PredictorGraph& g, const RoomEpisode& e, RoomPolicy& policy, const RoomRunConfig& c) {
  if (e.start < 0 || e.start >= g.size() || e.goal < 0 || e.goal >= N)
    throw toponav::Error(g.building, "room episode outside the graph");
  const std::vector<int> to_goal = hops_to_type(g, e.goal);
  if (to_goal[static_cast<size_t>(e.start)] < 1)
    throw toponav::Error(g.building, "room episode whose goal type is unreachable or already the start's");
  const uint64_t ep_seed = sim::hash64("room-episode/" + std::to_string(c.seed) + "/" + g.building + "/" +
                                       std::to_string(e.start) + "/" + std::to_string(e.goal));
  auto perceive = [&](int room, int from) {
    const int truth = g.type[static_cast<size_t>(room)];
    if (c.perfect) return one_hot_index(truth);
    sim::Rng rng(sim::hash64(std::to_string(ep_seed) + "/" + std::to_string(room) + "/" + std::to_string(from)));
    return noisy_posterior(truth, rng);
  };
  const char goal_code = sim::kRegionCodes[static_cast<size_t>(e.goal)].code;

  RoomRun run;
  int cur = e.start;
  run.rooms.push_back(cur);
  std::vector<int> visits(static_cast<size_t>(g.size()), 0), known_index(static_cast<size_t>(g.size()), -1);
  SceneGraph known;
  known.building = g.building;
  std::vector<int> known_visits;
  auto enter = [&](int room) {
    ++visits[static_cast<size_t>(room)];
    if (known_index[static_cast<size_t>(room)] < 0) {
      known_index[static_cast<size_t>(room)] = static_cast<int>(known.rooms.size());
      RoomNode n;
      n.id = static_cast<int>(known.rooms.size());
      n.probs = perceive(room, -1);
      for (double p : n.probs) n.log_probs.push_back(std::log(std::max(p, 1e-12)));
      known.rooms.push_back(std::move(n));
      known_visits.push_back(0);
    }
    ++known_visits[static_cast<size_t>(known_index[static_cast<size_t>(room)])];
  };
  enter(cur);
  std::vector<float> previous = previous_row(nullptr, false);
  policy.begin(e.goal);
  for (int step = 0; step < c.max_steps; ++step) {
    const std::vector<int>& nb = g.adjacent[static_cast<size_t>(cur)];
    RoomView v;
    v.goal = e.goal, v.step = step, v.max_steps = c.max_steps;
    v.current = known.rooms[static_cast<size_t>(known_index[static_cast<size_t>(cur)])].probs;
    for (int r : nb) v.candidates.push_back(perceive(r, cur)), v.candidate_visits.push_back(visits[static_cast<size_t>(r)]);
    v.current_visits = visits[static_cast<size_t>(cur)];
    v.known = &known;
    v.known_current = known_index[static_cast<size_t>(cur)];
    v.known_visits = known_visits;
    Prediction prediction;
    if (c.predictor) {
      prediction = c.predictor->predict({&known, v.known_current, goal_code});
      v.prediction = &prediction;
    }
    v.previous = previous;
    const std::vector<double> s = policy.scores(v);
    if (s.size() != nb.size() + 1) throw toponav::Error(g.building, "a room policy scored the wrong number of actions");
    std::vector<bool> masked = c.map_rule ? map_mask(g, cur, visits) : std::vector<bool>(nb.size(), false);
    masked.push_back(c.stop_rule && !goal_in_top_k(v.current, e.goal, c.top_k));  // STOP
    // Teacher: STOP in a goal-type room, else one hop closer (lowest index among ties).
    int teacher = static_cast<int>(nb.size());
    if (g.type[static_cast<size_t>(cur)] != e.goal)
      for (size_t i = 0; i < nb.size(); ++i)
        if (to_goal[static_cast<size_t>(nb[i])] == to_goal[static_cast<size_t>(cur)] - 1) {
          teacher = static_cast<int>(i);
          break;
        }
    int action = -1;
    if (static_cast<size_t>(step) < c.forced.size()) {
      action = c.forced[static_cast<size_t>(step)];
      if (action < 0 || action >= static_cast<int>(s.size()) || masked[static_cast<size_t>(action)])
        throw toponav::Error(g.building, "a forced room action is not open");
    } else if (c.sample) {
      double top = -std::numeric_limits<double>::infinity(), sum = 0.0;
      for (size_t i = 0; i < s.size(); ++i)
        if (!masked[i]) top = std::max(top, s[i]);
      std::vector<double> w(s.size(), 0.0);
      for (size_t i = 0; i < s.size(); ++i)
        if (!masked[i]) sum += w[i] = std::exp(s[i] - top);
      double r = c.sample() * sum;
      for (size_t i = 0; i < w.size() && action < 0; ++i) {
        if (w[i] > 0 && r < w[i]) action = static_cast<int>(i);
        r -= w[i];
      }
      for (size_t i = s.size(); action < 0 && i-- > 0;)  // rounding ran past the end: the last open action
        if (!masked[i]) action = static_cast<int>(i);
      if (action < 0) action = static_cast<int>(s.size()) - 1;
    } else {
      double best = -std::numeric_limits<double>::infinity();
      for (size_t i = 0; i + 1 < s.size(); ++i)
        if (!masked[i] && s[i] > best) best = s[i], action = static_cast<int>(i);
      if (action < 0 || (!masked.back() && s.back() > best)) action = static_cast<int>(nb.size());
    }
    int open_teacher = -1;
    if (g.type[static_cast<size_t>(cur)] == e.goal && !masked.back()) open_teacher = static_cast<int>(nb.size());
    else
      for (size_t i = 0; i < nb.size(); ++i)
        if (!masked[i] && (open_teacher < 0 || to_goal[static_cast<size_t>(nb[i])] < to_goal[static_cast<size_t>(nb[static_cast<size_t>(open_teacher)])]))
          open_teacher = static_cast<int>(i);
    if (open_teacher < 0) open_teacher = teacher;
    run.teacher.push_back(teacher);
    run.open_teacher.push_back(open_teacher);
    run.masked.push_back(masked);
    run.actions.push_back(action);
    if (action == static_cast<int>(nb.size())) {
      run.stopped = true;
      break;
    }
    const int next = nb[static_cast<size_t>(action)];
    previous = previous_row(&v.candidates[static_cast<size_t>(action)], true);
    const int a = known_index[static_cast<size_t>(cur)];
    enter(next);
    const int b = known_index[static_cast<size_t>(next)];
    const std::pair<int, int> edge{std::min(a, b), std::max(a, b)};
    if (std::find(known.room_edges.begin(), known.room_edges.end(), edge) == known.room_edges.end())
      known.room_edges.push_back(edge);
    cur = next;
    ++run.hops;
    run.rooms.push_back(cur);
  }
  run.success = g.type[static_cast<size_t>(cur)] == e.goal;
  run.shortest = bfs_hops(g, {e.start})[static_cast<size_t>(cur)];
  run.spl = run.success ? static_cast<double>(run.shortest) / std::max(run.shortest, run.hops) : 0.0;
  return run;
}

RoomScores score_room_runs(const std::vector<RoomRun>& runs) {
  RoomScores s;
  s.episodes = static_cast<int>(runs.size());
  for (const RoomRun& r : runs) s.sr += r.success ? 1.0 : 0.0, s.spl += r.spl;
  if (s.episodes > 0) s.sr *= 100.0 / s.episodes, s.spl *= 100.0 / s.episodes;
  return s;
}

double room_reward(const RoomRun& r) { return (r.success ? 1.0 : 0.0) + r.spl; }

namespace {

/// Closed actions leave the softmax (the action taken, or the teacher, stays in).
std::vector<models::Var> open_logits(std::vector<models::Var> logits, const RoomRun& r, const std::vector<int>& keep) {
  for (size_t t = 0; t < logits.size(); ++t) {
    models::Tensor m({1, static_cast<int>(r.masked[t].size())});
    bool any = false;
    for (size_t i = 0; i < r.masked[t].size(); ++i)
      if (r.masked[t][i] && static_cast<int>(i) != keep[t]) m[i] = -1e4f, any = true;
    if (any) logits[t] = models::add(logits[t], models::constant(std::move(m)));
  }
  return logits;
}

struct ImprovementStep {
  models::Var loss;  //!< null when no step of the run was informative
  bool greedy_success = false, best_success = false;
};

/// One episode of rollout improvement (RoomTraining::improve_epochs): the greedy run with its
/// tape, every open action of every step tried and continued greedily, the soft targets.
ImprovementStep improvement_loss(const models::NavigatorNet& net, const PredictorGraph& g, const RoomEpisode& e,
                                 const RoomRunConfig& rc, const RoomTraining& opt) {
  const double tau = static_cast<double>(opt.improve_temperature);
  LearnedRoomPolicy policy(net, true, opt.residual_on);
  const RoomRun greedy = run_room_episode(g, e, policy, rc);
  const double r_greedy = room_reward(greedy);
  ImprovementStep out;
  out.greedy_success = out.best_success = greedy.success;
  const std::vector<models::Var> logits = open_logits(policy.logits(), greedy, greedy.actions);
  RoomRunConfig fork = rc;
  for (size_t t = 0; t < greedy.actions.size(); ++t) {
    const std::vector<bool>& masked = greedy.masked[t];
    std::vector<double> ret(masked.size(), 0.0);
    fork.forced.assign(greedy.actions.begin(), greedy.actions.begin() + static_cast<std::ptrdiff_t>(t));
    fork.forced.push_back(0);
    double hi = -std::numeric_limits<double>::infinity(), lo = std::numeric_limits<double>::infinity();
    for (size_t a = 0; a < masked.size(); ++a) {
      if (masked[a]) continue;
      if (static_cast<int>(a) == greedy.actions[t]) ret[a] = r_greedy;
      else {
        fork.forced.back() = static_cast<int>(a);
        LearnedRoomPolicy rollout(net, false, opt.residual_on);
        const RoomRun r = run_room_episode(g, e, rollout, fork);
        ret[a] = room_reward(r);
        out.best_success = out.best_success || r.success;
      }
      hi = std::max(hi, ret[a]), lo = std::min(lo, ret[a]);
    }
    if (!(hi - lo > 1e-9)) continue;  // every open action returns the same: nothing to learn here
    models::Tensor target({1, static_cast<int>(masked.size())});
    double z = 0.0;
    for (size_t a = 0; a < masked.size(); ++a)
      if (!masked[a]) z += std::exp((ret[a] - hi) / tau);
    for (size_t a = 0; a < masked.size(); ++a)
      if (!masked[a]) target[a] = static_cast<float>(std::exp((ret[a] - hi) / tau) / z);
    const models::Var l = models::soft_cross_entropy(logits[t], target);
    out.loss = out.loss ? models::add(out.loss, l) : l;
  }
  return out;
}

}  // namespace

models::NavigatorNet train_room_navigator(const std::vector<PredictorGraph>& graphs, bool graph_variant,
                                          const RoomRunConfig& run, const RoomTraining& opt, std::vector<float>* curve,
                                          const std::function<void(int, float)>& progress, RoomImproveLog* improve) {
  const std::vector<RoomEpisode> episodes = room_episodes(graphs);
  if (episodes.empty()) throw toponav::Error("train navigator", "the training graphs give no room episode");
  if (opt.epochs < 0 || opt.improve_epochs < 0 || opt.epochs + opt.improve_epochs < 1 || opt.batch < 1)
    throw toponav::Error("train navigator", "some epochs and a batch of at least 1 are needed");
  models::Rng rng(opt.seed);
  models::NavigatorConfig nc = navigator_config(graph_variant);
  nc.residual = opt.residual_on != nullptr;
  models::NavigatorNet net(nc, rng);
  models::Adam adam(values_of(net.trainable()), {.lr = opt.lr});
  std::vector<size_t> order(episodes.size());
  std::iota(order.begin(), order.end(), size_t{0});
  for (int epoch = 0; epoch < opt.epochs; ++epoch) {
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng.index(static_cast<int>(i)))]);
    const size_t n = opt.episodes_per_epoch > 0 ? std::min(order.size(), static_cast<size_t>(opt.episodes_per_epoch)) : order.size();
    RoomRunConfig rc = run;
    rc.seed = run.seed * 1000003ull + static_cast<uint64_t>(epoch);  // fresh noisy draws each epoch
    rc.sample = [&rng] { return rng.uniform(); };
    double total = 0.0;
    for (size_t start = 0; start < n; start += static_cast<size_t>(opt.batch)) {
      const size_t end = std::min(n, start + static_cast<size_t>(opt.batch));
      adam.zero_grad();
      for (size_t k = start; k < end; ++k) {
        const RoomEpisode& e = episodes[order[k]];
        LearnedRoomPolicy policy(net, true, opt.residual_on);
        const RoomRun r = run_room_episode(graphs[static_cast<size_t>(e.graph)], e, policy, rc);
        const models::Var loss = models::episode_loss(open_logits(policy.logits(), r, r.open_teacher), r.open_teacher);
        total += static_cast<double>(loss->value[0]);
        models::backward(models::scale(loss, 1.0f / static_cast<float>(end - start)));
      }
      adam.step();
    }
    adam.zero_grad();
    const float mean = static_cast<float>(total / static_cast<double>(n));
    if (curve) curve->push_back(mean);
    if (progress) progress(epoch, mean);
  }
  if (opt.improve_epochs > 0) {
    models::Adam adam2(values_of(net.trainable()), {.lr = opt.improve_lr});
    for (int epoch = 0; epoch < opt.improve_epochs; ++epoch) {
      for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng.index(static_cast<int>(i)))]);
      const size_t n = opt.episodes_per_epoch > 0 ? std::min(order.size(), static_cast<size_t>(opt.episodes_per_epoch)) : order.size();
      RoomRunConfig rc = run;
      rc.seed = run.seed * 1000003ull + static_cast<uint64_t>(opt.epochs + epoch);
      double greedy_successes = 0.0, best_successes = 0.0;
      for (size_t start = 0; start < n; start += static_cast<size_t>(opt.batch)) {
        const size_t end = std::min(n, start + static_cast<size_t>(opt.batch));
        adam2.zero_grad();
        for (size_t k = start; k < end; ++k) {
          const RoomEpisode& e = episodes[order[k]];
          const ImprovementStep st = improvement_loss(net, graphs[static_cast<size_t>(e.graph)], e, rc, opt);
          greedy_successes += st.greedy_success ? 1.0 : 0.0;
          best_successes += st.best_success ? 1.0 : 0.0;
          if (st.loss) models::backward(models::scale(st.loss, 1.0f / static_cast<float>(end - start)));
        }
        adam2.step();
      }
      adam2.zero_grad();
      const float sr = static_cast<float>(100.0 * greedy_successes / static_cast<double>(n));
      if (improve) improve->greedy_sr.push_back(sr), improve->best_sr.push_back(static_cast<float>(100.0 * best_successes / static_cast<double>(n)));
      if (progress) progress(opt.epochs + epoch, sr);
    }
  }
  return net;
}

}  // namespace toponav::engine
