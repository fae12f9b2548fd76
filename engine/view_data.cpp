#include "engine/view_data.h"

#include <algorithm>

#include "engine/view_features.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/simulator.h"

namespace toponav::engine {

ViewSamples view_samples(const models::RoomClassifier& cnn, const PanoramaSet& ps, const std::vector<std::filesystem::path>& dirs,
                         const std::string& classes) {
  const models::ImageSet& images = ps.images.front();
  const int n = images.size();
  const int dim = view_row_dim(cnn.feature_dim());
  ViewSamples out;
  std::vector<float> rows;
  constexpr int kBatch = 32;
  std::vector<FeatureMap> maps;  // of the current batch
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
        const models::Tensor map = cnn.forward(batch).map;
        maps.clear();
        for (int k = 0; k < m; ++k) maps.push_back(feature_map_of(map, k));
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
        view_row(fm, sim::heading_between(here.position, to.position), std::atan2(d.z(), std::hypot(d.x(), d.y())), d.norm(),
                 rows.data() + at);
        out.set.labels.push_back(static_cast<int>(label));
        out.other_room.push_back(to.region_index != here.region_index);
      }
    }
    out.buildings += out.set.labels.size() > before;
  }
  out.set.rows = models::Tensor::from({static_cast<int>(out.set.labels.size()), dim}, std::move(rows));
  return out;
}

}  // namespace toponav::engine
