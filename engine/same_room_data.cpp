#include "engine/same_room_data.h"

#include <algorithm>

#include "models/init.h"

namespace toponav::engine {

int viewpoint_floor(const sim::Building& b, int vp) {
  const sim::Region* r = b.find_region(b.nav.viewpoints[static_cast<size_t>(vp)].region_index);
  return r ? r->floor : -1;
}

std::vector<int> labelled_viewpoints(const sim::Building& b) {
  std::vector<int> v;
  for (int i = 0; i < b.nav.size(); ++i)
    if (b.nav.viewpoints[static_cast<size_t>(i)].included && b.nav.viewpoints[static_cast<size_t>(i)].region_index >= 0)
      v.push_back(i);
  return v;
}

std::vector<models::LabelledPair> sample_pairs(const sim::Building& b, const std::vector<int>& vps,
                                               const PairSampling& s, uint64_t seed) {
  std::vector<models::LabelledPair> same, near, far;
  const int n = static_cast<int>(vps.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const sim::Viewpoint& a = b.nav.viewpoints[static_cast<size_t>(vps[static_cast<size_t>(i)])];
      const sim::Viewpoint& c = b.nav.viewpoints[static_cast<size_t>(vps[static_cast<size_t>(j)])];
      const bool close = viewpoint_floor(b, vps[static_cast<size_t>(i)]) == viewpoint_floor(b, vps[static_cast<size_t>(j)]) &&
                         (a.position - c.position).norm() <= kPairRange;
      if (a.region_index == c.region_index) {
        if (close) same.push_back({i, j, 1.0f});
      } else {
        (close ? near : far).push_back({i, j, 0.0f});
      }
    }
  models::Rng rng(seed);
  auto shuffle = [&](std::vector<models::LabelledPair>& v) {
    for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[static_cast<size_t>(rng.index(static_cast<int>(i)))]);
  };
  shuffle(same);
  shuffle(near);
  shuffle(far);
  int far_n = std::min(static_cast<int>(far.size()), static_cast<int>(s.per_class * s.far_share));
  int k = std::min({s.per_class, static_cast<int>(same.size()), static_cast<int>(near.size()) + far_n});
  far_n = std::min(far_n, k);
  const int near_n = std::min(k - far_n, static_cast<int>(near.size()));
  k = near_n + far_n;
  std::vector<models::LabelledPair> out(same.begin(), same.begin() + k);
  out.insert(out.end(), near.begin(), near.begin() + near_n);
  out.insert(out.end(), far.begin(), far.begin() + far_n);
  return out;
}

}  // namespace toponav::engine
