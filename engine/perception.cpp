#include "engine/perception.h"

#include <algorithm>
#include <cmath>

#include "engine/same_room_data.h"
#include "sim/region_codes.h"
#include "sim/rng.h"

namespace toponav::engine {

double type_agreement(const ClassDistribution& p, const ClassDistribution& q) {
  double bc = 0.0;
  for (size_t k = 0; k < std::min(p.size(), q.size()); ++k) bc += std::sqrt(std::max(0.0, p[k]) * std::max(0.0, q[k]));
  return std::min(1.0, bc);
}

void ViewEvidence::add(const ClassDistribution& view) {
  if (log_sum.empty()) log_sum.assign(view.size(), 0.0);
  for (size_t k = 0; k < std::min(log_sum.size(), view.size()); ++k) log_sum[k] += std::log(std::max(view[k], 1e-6));
  ++views;
}

namespace {

/// p_k · exp(β (L_k − max L)), renormalised (the max keeps exp from underflowing; it cancels).
ClassDistribution weighted_product(const ClassDistribution& p, const ClassDistribution& log_sum, double beta) {
  ClassDistribution out = p;
  const double top = *std::max_element(log_sum.begin(), log_sum.end());
  double sum = 0.0;
  for (size_t k = 0; k < std::min(out.size(), log_sum.size()); ++k) sum += out[k] *= std::exp(beta * (log_sum[k] - top));
  if (!(sum > 0.0)) return p;
  for (double& x : out) x /= sum;
  return out;
}

}  // namespace

ClassDistribution ViewEvidence::distribution() const {
  if (views == 0) return {};
  return weighted_product(ClassDistribution(log_sum.size(), 1.0), log_sum, 1.0);
}

ClassDistribution fuse_view_evidence(const ClassDistribution& panorama, const ViewEvidence& views, double beta) {
  if (beta <= 0.0 || views.views == 0) return panorama;
  return weighted_product(panorama, views.log_sum, beta);
}

std::vector<double> OraclePerception::room_scores(const std::vector<RoomMemory>& rooms) const {
  std::vector<double> out;
  for (const RoomMemory& r : rooms)
    out.push_back(r.camera_scores.empty() ? 0.0 : *std::max_element(r.camera_scores.begin(), r.camera_scores.end()));
  return out;
}

std::vector<double> Perception::room_scores(const ClassDistribution& here, const std::vector<RoomMemory>& rooms) const {
  std::vector<double> out;
  for (const RoomMemory& r : rooms) {
    double mean = 0.0;
    for (double s : r.camera_scores) mean += s;
    mean = r.camera_scores.empty() ? 0.0 : mean / static_cast<double>(r.camera_scores.size());
    out.push_back(mean * (r.probs ? type_agreement(here, *r.probs) : 1.0));
  }
  return out;
}
namespace {

constexpr int N = sim::kNumRegionCodes;
constexpr double kCorrect = 0.70;  //!< per-class accuracy of the noisy oracle
constexpr double kInGroup = 0.24;  //!< mass on the other members of the true class's group
                                   //!< (the rest, 0.06, spreads over all other classes)

int code_index(char c) { return sim::region_code_index(c).value_or(sim::kOtherRoomIndex); }

}  // namespace

ClassDistribution noisy_posterior(int truth, sim::Rng& rng) {
  const auto& m = noisy_confusion_matrix();
  const int observed = rng.weighted(m[static_cast<size_t>(truth)]);
  // Posterior of the observation under a uniform prior: p(t | o) ∝ C[t][o].
  ClassDistribution p(N);
  double sum = 0.0;
  for (int t = 0; t < N; ++t) sum += p[static_cast<size_t>(t)] = m[static_cast<size_t>(t)][static_cast<size_t>(observed)];
  for (double& x : p) x /= sum;
  return p;
}

const std::vector<std::string>& similarity_groups() {
  static const std::vector<std::string> groups = {
      "lfnvr",  // living room, family room, lounge, tv room, rec room
      "atS",    // bathroom, toilet, spa
      "boz",    // bedroom, office, other room
      "kdBD",   // kitchen, dining room, bar, dining booth
      "he",     // hallway, entryway
      "cuj",    // closet, utility room, laundry room
      "pyx",    // porch, balcony, outdoor
      "miC",    // meeting room, library, classroom
      "gw",     // garage, workout room
      "sZ",     // stairs, junk
  };
  return groups;
}

const std::vector<std::vector<double>>& noisy_confusion_matrix() {
  static const std::vector<std::vector<double>> m = [] {
    std::vector<std::vector<double>> c(N, std::vector<double>(N, 0.0));
    for (int t = 0; t < N; ++t) {
      const char code = sim::kRegionCodes[t].code;
      std::string group;
      for (const auto& g : similarity_groups())
        if (g.find(code) != std::string::npos) group = g;
      std::vector<int> mates;
      for (char o : group)
        if (o != code) mates.push_back(code_index(o));
      c[t][t] = kCorrect;
      const double rest = 1.0 - kCorrect - (mates.empty() ? 0.0 : kInGroup);
      for (int m2 : mates) c[t][m2] += kInGroup / mates.size();
      const int others = N - 1 - static_cast<int>(mates.size());
      for (int o = 0; o < N; ++o)
        if (o != t && std::find(mates.begin(), mates.end(), o) == mates.end()) c[t][o] += rest / others;
    }
    return c;
  }();
  return m;
}

ClassDistribution one_hot(char code) {
  ClassDistribution p(N, 0.0);
  const auto i = sim::region_code_index(code);
  if (!i) return ClassDistribution(N, 1.0 / N);
  p[*i] = 1.0;
  return p;
}

char argmax_code(const ClassDistribution& p) {
  return sim::kRegionCodes[std::max_element(p.begin(), p.end()) - p.begin()].code;
}

std::vector<std::pair<int, double>> view_cone(const sim::NavGraph& g, int from, int to) {
  const Eigen::Vector3d here = g.viewpoints[from].position;
  const Eigen::Vector3d dir = (g.viewpoints[to].position - here).normalized();
  const double cos_sector = std::cos(30.0 * M_PI / 180.0);
  std::vector<std::pair<int, double>> cone;
  for (int u = 0; u < g.size(); ++u) {
    if (u == from || !g.viewpoints[u].included || g.viewpoints[u].region_index < 0) continue;
    if (u != to && !g.visible[from][u]) continue;
    const Eigen::Vector3d d = g.viewpoints[u].position - here;
    const double len = d.norm();
    if (u != to && (len < 1e-6 || d.dot(dir) / len < cos_sector)) continue;
    cone.emplace_back(u, 1.0 / (1.0 + len));
  }
  return cone;
}

ClassDistribution OraclePerception::classify_view(const OracleQuery& q, int to) const {
  const int from = q.viewpoint;
  ClassDistribution p(N, 0.0);
  double total = 0.0;
  for (const auto& [u, w] : view_cone(q.truth->nav(), from, to)) {
    const ClassDistribution q2 = observe(q, u, from);
    for (int k = 0; k < N; ++k) p[k] += w * q2[k];
    total += w;
  }
  if (total <= 0) return ClassDistribution(N, 1.0 / N);
  for (double& x : p) x /= total;
  return p;
}

namespace {

class TruePerception final : public OraclePerception {
 public:
  ClassDistribution classify(const OracleQuery& q) const override { return one_hot(q.truth->type(q.viewpoint)); }
  ClassDistribution observe(const OracleQuery& q, int vp, int) const override { return one_hot(q.truth->type(vp)); }
  std::vector<double> same_room(const OracleQuery& q, const std::vector<int>& others) const override {
    std::vector<double> s;
    const int r = q.truth->region(q.viewpoint);
    for (int o : others) s.push_back(r >= 0 && q.truth->region(o) == r ? 1.0 : 0.0);
    return s;
  }
  std::string name() const override { return "ground-truth (P*)"; }
};

class NoisyOracle final : public OraclePerception {
 public:
  ClassDistribution classify(const OracleQuery& q) const override { return observe(q, q.viewpoint, -1); }
  ClassDistribution observe(const OracleQuery& q, int vp, int from) const override {
    const sim::NavGraph& g = q.truth->nav();
    const int truth = code_index(g.viewpoints[vp].region_code);
    sim::Rng rng(sim::hash64("classify/" + std::to_string(q.seed) + "/" + g.viewpoints[vp].id + "/" +
                             (from >= 0 ? g.viewpoints[from].id : std::string("pano"))));
    return noisy_posterior(truth, rng);
  }
  /// One decision error per camera (probability kSameRoomError), not per pair: flipping pairs
  /// independently makes a camera scored against many earlier ones merge almost surely. An
  /// erring camera either splits from its true room (every same-room score low) or merges with
  /// a nearby different room (one camera on its floor within kPairRange scored high), whichever
  /// is possible, evenly when both are.
  std::vector<double> same_room(const OracleQuery& q, const std::vector<int>& others) const override {
    const sim::Building& b = q.truth->building();
    const int vp = q.viewpoint;
    const int r = b.nav.viewpoints[vp].region_index;
    std::vector<bool> same(others.size());
    std::vector<size_t> true_room, near_other;
    for (size_t i = 0; i < others.size(); ++i) {
      const auto& o = b.nav.viewpoints[others[i]];
      same[i] = r >= 0 && o.region_index == r;
      if (same[i]) true_room.push_back(i);
      else if (viewpoint_floor(b, others[i]) == viewpoint_floor(b, vp) &&
               (o.position - b.nav.viewpoints[vp].position).norm() <= kPairRange)
        near_other.push_back(i);
    }
    sim::Rng decision(sim::hash64("same/" + std::to_string(q.seed) + "/" + b.nav.viewpoints[vp].id));
    if (decision.chance(kSameRoomError)) {
      const bool merge = !near_other.empty() && (true_room.empty() || decision.chance(0.5));
      for (size_t i : true_room) same[i] = false;
      if (merge) same[near_other[static_cast<size_t>(decision.range(0, static_cast<int>(near_other.size()) - 1))]] = true;
    }
    std::vector<double> s;
    for (size_t i = 0; i < others.size(); ++i) {
      sim::Rng rng(sim::hash64("same/" + std::to_string(q.seed) + "/" + b.nav.viewpoints[vp].id + "/" +
                               b.nav.viewpoints[others[i]].id));
      s.push_back(std::clamp((same[i] ? 0.8 : 0.2) + rng.uniform(-0.15, 0.15), 0.0, 1.0));
    }
    return s;
  }
  std::string name() const override { return "noisy-oracle (stand-in for the learned classifiers)"; }

 private:
  static constexpr double kSameRoomError = 0.12;  //!< share of wrong same-room decisions
};

}  // namespace

std::unique_ptr<OraclePerception> make_ground_truth_perception() { return std::make_unique<TruePerception>(); }
std::unique_ptr<OraclePerception> make_noisy_oracle_perception() { return std::make_unique<NoisyOracle>(); }

}  // namespace toponav::engine
