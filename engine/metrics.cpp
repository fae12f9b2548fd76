#include "engine/metrics.h"

#include <algorithm>
#include <limits>
#include <set>
#include <stdexcept>

#include "engine/geodesic.h"
#include "sim/object_visibility.h"

namespace toponav::engine {
namespace {

template <class Map>
const auto& find_or(const Map& m, const typename Map::key_type& key, const typename Map::mapped_type& fallback) {
  const auto it = m.find(key);
  return it == m.end() ? fallback : it->second;
}

/// A viewpoint is in a goal-type room when it is in some region and that region has the type.
bool in_type(const sim::Viewpoint& v, char code) {
  return code != 0 && v.region_index >= 0 && v.region_code == code;
}

/// Entering = arriving from another viewpoint; repeated consecutive entries (a turn in place in
/// R2R trajectories) do not enter again. The start counts as entered once.
bool has_loop(const std::vector<int>& t) {
  std::map<int, int> entered;
  for (size_t i = 0; i < t.size(); ++i)
    if (i == 0 || t[i] != t[i - 1])
      if (++entered[t[i]] >= 3) return true;
  return false;
}

}  // namespace

ScoringContext::ScoringContext(const sim::Building& b) : ScoringContext(b, sim::visible_objects(b)) {}

ScoringContext::ScoringContext(const sim::Building& b, const std::vector<std::vector<int>>& visible)
    : building_(&b) {
  const sim::NavGraph& g = b.nav;
  const int n = g.size();
  if (static_cast<int>(visible.size()) != n)
    throw std::invalid_argument("ScoringContext: visibility table of " + std::to_string(visible.size()) +
                                " viewpoints for a graph of " + std::to_string(n));
  unreachable_.assign(n, kUnreachable);
  nowhere_.assign(n, 0);

  std::set<int> regions;
  std::set<char> types;
  for (const sim::Viewpoint& v : g.viewpoints) {
    if (!v.included || v.region_index < 0) continue;
    regions.insert(v.region_index);
    if (v.region_code) types.insert(v.region_code);
  }
  for (int r : regions) to_region_[r] = distance_field(g, viewpoints_of_region(g, r)).distance;
  for (char c : types) to_type_[c] = distance_field(g, viewpoints_of_type(g, c)).distance;

  for (const sim::Object& obj : b.objects) {
    const std::vector<int> seeing = sim::viewpoints_seeing(visible, obj.id);
    std::vector<uint8_t> ok(n, 0);
    std::vector<int> sources;
    for (int v = 0; v < n; ++v) {
      if (!g.viewpoints[v].included) continue;
      for (int w : seeing)
        if ((g.viewpoints[v].position - g.viewpoints[w].position).norm() <= kObjectSuccessRadius) {
          ok[v] = 1;
          sources.push_back(v);
          break;
        }
    }
    to_object_[obj.id] = distance_field(g, sources).distance;
    object_success_[obj.id] = std::move(ok);
  }
}

const std::vector<double>& ScoringContext::to_region(int region_index) const {
  return find_or(to_region_, region_index, unreachable_);
}

const std::vector<double>& ScoringContext::to_type(char code) const { return find_or(to_type_, code, unreachable_); }

const std::vector<double>& ScoringContext::to_object(int object_id) const {
  return find_or(to_object_, object_id, unreachable_);
}

const std::vector<uint8_t>& ScoringContext::object_success(int object_id) const {
  return find_or(object_success_, object_id, nowhere_);
}

char goal_type(const sim::Building& b, const Episode& e) {
  if (e.goal_region_label) return e.goal_region_label;
  if (e.obj_id)
    for (const sim::Object& obj : b.objects)
      if (obj.id == *e.obj_id) return b.region_code(obj.region);
  return 0;
}

Outcome score_episode(const ScoringContext& ctx, const Episode& e, const EpisodeRun& run) {
  const sim::NavGraph& g = ctx.building().nav;
  const std::vector<int>& t = run.trajectory;
  if (t.empty()) throw std::invalid_argument(run.instr_id + ": empty trajectory");
  for (int v : t)
    if (v < 0 || v >= g.size())
      throw std::invalid_argument(run.instr_id + ": viewpoint index " + std::to_string(v) + " out of range");

  Outcome o;
  o.instr_id = run.instr_id;
  o.stopped = run.stopped;
  o.goal = goal_type(ctx.building(), e);
  o.goal_object = e.obj_id;
  const int start = t.front();
  const int end = t.back();  // scored whether the agent stopped or ran out of steps
  const sim::Viewpoint& last = g.viewpoints[end];
  o.stop_viewpoint = last.id;
  o.stop_region = last.region_index;
  o.stop_type = last.region_index >= 0 ? last.region_code : 0;
  o.steps = static_cast<int>(t.size()) - 1;
  o.path_length = path_length(g, t);

  const std::vector<double>& to_goal_type = ctx.to_type(o.goal);
  o.nav_error = to_goal_type[end];
  if (e.obj_id) {
    const std::vector<uint8_t>& ok = ctx.object_success(*e.obj_id);
    o.success = ok[end];
    o.oracle_success = std::any_of(t.begin(), t.end(), [&](int v) { return ok[v] != 0; });
    // No region decides object success, so both SPL variants measure the shortest path to the
    // nearest success location (a viewpoint within 3 m of one that sees the target).
    o.shortest_to_goal = ctx.to_object(*e.obj_id)[start];
    o.shortest_to_stop_region = o.shortest_to_goal;
    o.grounded = o.success && run.pred_obj_id == e.obj_id;
  } else {
    o.success = in_type(last, o.goal);
    o.oracle_success = std::any_of(t.begin(), t.end(), [&](int v) { return in_type(g.viewpoints[v], o.goal); });
    o.shortest_to_goal = to_goal_type[start];
    // Outside any region there is no "region it stopped in"; S = 0 there anyway.
    o.shortest_to_stop_region = o.stop_region >= 0 ? ctx.to_region(o.stop_region)[start] : o.shortest_to_goal;
    o.grounded = o.success;  // nothing to ground: the goal is reached
  }

  const bool object_goal = e.obj_id.has_value();
  const bool right_type = o.goal != 0 && o.stop_type == o.goal;
  if (o.stopped && !right_type) o.tags.push_back("wrong_room_stop");
  if (!o.stopped) o.tags.push_back("timeout");
  if (object_goal && o.stopped && right_type && !o.success) o.tags.push_back("right_type_wrong_room");
  if (o.oracle_success && !o.success) o.tags.push_back("missed_goal");
  if (object_goal && o.success && !o.grounded) o.tags.push_back("missed_object");
  if (has_loop(t)) o.tags.push_back("loop");
  return o;
}

Outcome score_episode(const sim::Building& b, const Episode& e, const EpisodeRun& run) {
  return score_episode(ScoringContext(b), e, run);
}

void Metrics::set_prediction_accuracy(const std::vector<std::pair<std::string, std::optional<double>>>& per_entry) {
  prediction_next_room_accuracy_per_episode.clear();
  double sum = 0.0;
  int n = 0;
  for (const auto& [id, v] : per_entry) {
    prediction_next_room_accuracy_per_episode[id] = v;
    if (v) sum += *v, ++n;
  }
  prediction_next_room_accuracy = n ? std::optional<double>(sum / n) : std::nullopt;
}

double spl_term(bool success, double shortest, double path_length) {
  if (!success) return 0.0;
  const double m = std::max(shortest, path_length);
  return m > 0.0 ? shortest / m : 1.0;
}

Metrics aggregate(const std::vector<Outcome>& outcomes) {
  Metrics m;
  for (const std::string& tag : kFailureTags) m.tags[tag] = 0;
  m.episodes = static_cast<int>(outcomes.size());
  int failed = 0, wrong_room = 0, wrong_room_stop = 0;
  for (const Outcome& o : outcomes) {
    m.sr += o.success;
    m.osr += o.oracle_success;
    m.spl += spl_term(o.success, o.shortest_to_stop_region, o.path_length);
    m.spl_nearest += spl_term(o.success, o.shortest_to_goal, o.path_length);
    m.rgs += o.grounded;
    m.rgspl += spl_term(o.grounded, o.shortest_to_stop_region, o.path_length);
    m.nav_error += o.nav_error;
    if (!o.success) {
      ++failed;
      const bool other_type = o.goal == 0 || o.stop_type != o.goal;
      wrong_room += other_type;
      wrong_room_stop += other_type && o.stopped;
    }
    ++m.stop_confusion[o.goal ? o.goal : '-'][o.stop_type ? o.stop_type : '-'];
    for (const std::string& tag : o.tags) ++m.tags[tag];
  }
  if (m.episodes > 0) {
    const double n = m.episodes;
    m.sr *= 100.0 / n;
    m.osr *= 100.0 / n;
    m.spl *= 100.0 / n;
    m.spl_nearest *= 100.0 / n;
    m.rgs *= 100.0 / n;
    m.rgspl *= 100.0 / n;
    m.nav_error /= n;
  } else {  // an empty shard: nothing was scored, and 0 would read as "every entry failed"
    m.sr = m.osr = m.spl = m.spl_nearest = m.rgs = m.rgspl = m.nav_error = std::numeric_limits<double>::quiet_NaN();
  }
  if (failed > 0) {
    m.wrong_room_rate = 100.0 * wrong_room / failed;
    m.wrong_room_stop_rate = 100.0 * wrong_room_stop / failed;
  }
  return m;
}

}  // namespace toponav::engine
