#include "engine/view_data.h"

#include <algorithm>

#include "engine/perception.h"
#include "engine/view_features.h"
#include "models/error.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/simulator.h"

namespace toponav::engine {

ViewSamples view_samples(const models::RoomClassifier& cnn, const PanoramaSet& ps, const std::vector<std::filesystem::path>& dirs,
                         const std::string& classes, const ViewSampleOptions& options) {
  const models::ImageSet& images = ps.images.front();
  const int n = images.size(), nc = static_cast<int>(classes.size());
  if (options.fine && cnn.config().fine_dim() == 0)
    throw models::Error("view samples", "fine rows need a room classifier of at least two stages");
  const int dim = options.fine ? view_row_dim(cnn.feature_dim(), cnn.config().fine_dim()) : view_row_dim(cnn.feature_dim());
  ViewSamples out;
  std::vector<float> rows, targets;
  constexpr int kBatch = 32;
  std::vector<FeatureMap> maps, fines;  // of the current batch
  int map_base = 0;
  for (size_t bi = 0; bi < ps.building_ids.size(); ++bi) {
    // The set skips buildings without a mesh, so its k-th building is not dirs[k]: find the folder.
    const auto it = std::find_if(dirs.begin(), dirs.end(),
                                 [&](const std::filesystem::path& d) { return d.filename() == ps.building_ids[bi]; });
    if (it == dirs.end()) throw sim::Error(ps.building_ids[bi], "building of the panorama set is in none of the folders given");
    const sim::Building b = sim::load_building(*it, false);
    const size_t before = out.set.labels.size();
    for (int i = 0; i < n; ++i) {
      if (ps.building[static_cast<size_t>(i)] != static_cast<int>(bi)) continue;
      const auto v = b.nav.find(ps.viewpoint[static_cast<size_t>(i)]);
      if (!v) throw sim::Error(it->string(), "panorama set names viewpoint " + ps.viewpoint[static_cast<size_t>(i)] + ", not in the building");
      if (i < map_base || i >= map_base + static_cast<int>(maps.size())) {  // the batch holding image i
        map_base = i;
        const int m = std::min(kBatch, n - i);
        models::Tensor batch({m, 3, images.height, images.width});
        for (int k = 0; k < m; ++k) images.write(i + k, batch, k);
        const models::RoomClassifierOutput fw = cnn.forward(batch);
        maps.clear();
        fines.clear();
        for (int k = 0; k < m; ++k) {
          maps.push_back(feature_map_of(fw.map, k));
          if (options.fine) fines.push_back(feature_map_of(fw.fine_map, k));
        }
      }
      const FeatureMap& fm = maps[static_cast<size_t>(i - map_base)];
      const sim::Viewpoint& here = b.nav.viewpoints[static_cast<size_t>(*v)];
      for (int j : b.nav.neighbours(*v)) {
        const sim::Viewpoint& to = b.nav.viewpoints[static_cast<size_t>(j)];
        if (to.region_index < 0) continue;
        const size_t label = classes.find(to.region_code);
        if (label == std::string::npos) continue;
        const Eigen::Vector3d d = to.position - here.position;
        const size_t at = rows.size();
        rows.resize(at + static_cast<size_t>(dim));
        const double heading = sim::heading_between(here.position, to.position), elevation = std::atan2(d.z(), std::hypot(d.x(), d.y()));
        if (options.fine) view_row(fm, fines[static_cast<size_t>(i - map_base)], heading, elevation, d.norm(), rows.data() + at);
        else view_row(fm, heading, elevation, d.norm(), rows.data() + at);
        out.set.labels.push_back(static_cast<int>(label));
        if (options.cone) {  // the oracles' view of the same hop, over the classes
          std::vector<float> t(static_cast<size_t>(nc), 0.0f);
          double total = 0.0;
          for (const auto& [u, w] : view_cone(b.nav, *v, j)) {
            const size_t k = classes.find(b.nav.viewpoints[static_cast<size_t>(u)].region_code);
            if (k == std::string::npos) continue;
            t[k] += static_cast<float>(w);
            total += w;
          }
          if (total <= 0.0) t[label] = 1.0f, total = 1.0;
          for (float& x : t) targets.push_back(static_cast<float>(x / total));
        }
        out.other_room.push_back(to.region_index != here.region_index);
      }
    }
    out.buildings += out.set.labels.size() > before;
  }
  out.set.rows = models::Tensor::from({static_cast<int>(out.set.labels.size()), dim}, std::move(rows));
  if (options.cone) out.set.targets = models::Tensor::from({static_cast<int>(out.set.labels.size()), nc}, std::move(targets));
  return out;
}

}  // namespace toponav::engine
