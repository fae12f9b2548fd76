#include "engine/same_room_eval.h"

#include "engine/perception.h"
#include "engine/room_classifier_input.h"

#include <algorithm>
#include <string>

#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/rng.h"

namespace toponav::engine {

models::PairSet camera_pairs(const models::RoomClassifier& cnn, const engine::PanoramaSet& ps,
                             const std::vector<std::filesystem::path>& dirs, const engine::PairSampling& sampling,
                             uint64_t seed, int* buildings_used) {
  const models::ImageSet& images = ps.images.front();
  const int n = images.size(), F = cnn.feature_dim();
  models::PairSet set;
  std::vector<float> feats(static_cast<size_t>(n) * F), colours;
  constexpr int kBatch = 32;
  for (int i = 0; i < n; i += kBatch) {
    const int m = std::min(kBatch, n - i);
    models::Tensor batch({m, 3, images.height, images.width});
    for (int k = 0; k < m; ++k) images.write(i + k, batch, k);
    const models::RoomClassifierOutput out = cnn.forward(batch);
    std::copy(out.features.data.begin(), out.features.data.end(), feats.begin() + static_cast<long>(i) * F);
    for (int k = 0; k < m; ++k) {
      const std::vector<float> a = panorama_appearance(batch, k);  // what the agent's camera carries
      colours.insert(colours.end(), a.begin(), a.end());
    }
  }
  set.features = models::Tensor::from({n, F}, std::move(feats));
  set.appearance = models::Tensor::from({n, kAppearanceDim}, std::move(colours));
  set.positions.resize(static_cast<size_t>(n));
  int used = 0;
  for (size_t bi = 0; bi < ps.building_ids.size(); ++bi) {
    // The set skips buildings without a mesh, so its k-th building is not dirs[k]: find the folder.
    const auto it = std::find_if(dirs.begin(), dirs.end(),
                                 [&](const std::filesystem::path& d) { return d.filename() == ps.building_ids[bi]; });
    if (it == dirs.end()) throw sim::Error(ps.building_ids[bi], "building of the panorama set is in none of the folders given");
    const std::filesystem::path& dir = *it;
    const sim::Building b = sim::load_building(dir, false);
    std::vector<int> rows, vps;  // samples of this building, and their viewpoint indices
    for (int i = 0; i < n; ++i)
      if (ps.building[static_cast<size_t>(i)] == static_cast<int>(bi)) {
        const auto v = b.nav.find(ps.viewpoint[static_cast<size_t>(i)]);
        if (!v)
          throw sim::Error(dir.string(), "panorama set names viewpoint " + ps.viewpoint[static_cast<size_t>(i)] +
                                             ", not in the building");
        const auto& p = b.nav.viewpoints[static_cast<size_t>(*v)].position;
        set.positions[static_cast<size_t>(i)] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                 static_cast<float>(p.z())};
        rows.push_back(i);
        vps.push_back(*v);
      }
    const auto pairs = engine::sample_pairs(b, vps, sampling, sim::hash64(std::to_string(seed) + "/pairs/" + b.id));
    for (const auto& p : pairs) set.pairs.push_back({rows[static_cast<size_t>(p.a)], rows[static_cast<size_t>(p.b)], p.same});
    used += !pairs.empty();
  }
  if (buildings_used) *buildings_used = used;
  return set;
}

PairScores score_pairs(const models::SameRoomNet& net, const models::PairSet& data) {
  PairScores s;
  int right_same = 0, right_diff = 0;
  for (const auto& p : data.pairs) {
    const bool said_same = net.score(data.camera(p.a), data.camera(p.b)) > kSameRoomThreshold;  // the mapping rule
    if (p.same > 0.5f) ++s.same, right_same += said_same;
    else ++s.different, right_diff += !said_same;
  }
  const int total = s.same + s.different;
  s.accuracy = total ? 100.0 * (right_same + right_diff) / total : 0.0;
  s.same_room_recall = s.same ? 100.0 * right_same / s.same : 0.0;
  s.different_room_recall = s.different ? 100.0 * right_diff / s.different : 0.0;
  return s;
}

engine::PairSampling evaluation_sampling() {
  engine::PairSampling s;
  s.per_class = 300;
  s.far_share = 0.0;
  return s;
}

}  // namespace toponav::engine
