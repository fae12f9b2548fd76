#include "sim/render/colour_baseline.h"

#include <limits>

#include "sim/error.h"

namespace toponav::sim {

std::vector<ColourSample> colour_samples(const Building& b, const ColourSampleConfig& config) {
  if (!b.has_geometry()) throw Error(b.id, "no mesh: graph-only building");
  const PanoramaRenderer renderer(b, config.render);
  std::vector<ColourSample> out;
  RenderOutput r;
  for (const Viewpoint& v : b.nav.viewpoints) {
    if (!v.included || v.region_code == 0) continue;
    renderer.render_panorama_into(r, v.position.cast<float>(), 0.0, config.width, config.height);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (size_t i = 0; i + 2 < r.rgb.size(); i += 3) sum += Eigen::Vector3d(r.rgb[i], r.rgb[i + 1], r.rgb[i + 2]);
    const double n = static_cast<double>(r.rgb.size() / 3) * 255.0;
    out.push_back({v.region_code, (sum / n).cast<float>()});
  }
  return out;
}

ColourBaselineResult colour_baseline(const std::vector<ColourSample>& train, const std::vector<ColourSample>& test) {
  ColourBaselineResult res;
  std::map<char, Eigen::Vector3d> sums;
  for (const ColourSample& s : train) {
    ++res.per_class[s.code].train;
    auto [it, fresh] = sums.try_emplace(s.code, Eigen::Vector3d::Zero());
    it->second += s.mean.cast<double>();
  }
  for (auto& [code, sc] : res.per_class) sc.mean = (sums[code] / sc.train).cast<float>();
  int correct = 0;
  for (const ColourSample& s : test) {
    char best = 0;
    float best_d = std::numeric_limits<float>::infinity();
    for (const auto& [code, sc] : res.per_class) {
      if (sc.train == 0) continue;
      const float d = (s.mean - sc.mean).squaredNorm();
      if (d < best_d) best_d = d, best = code;
    }
    ColourClassScore& sc = res.per_class[s.code];
    ++sc.test;
    if (best == s.code) ++sc.correct, ++correct;
  }
  res.train_samples = static_cast<int>(train.size());
  res.test_samples = static_cast<int>(test.size());
  int classes = 0;
  double recall = 0.0;
  for (const auto& [code, sc] : res.per_class)
    if (sc.test > 0) ++classes, recall += static_cast<double>(sc.correct) / sc.test;
  res.class_avg_top1 = classes ? 100.0 * recall / classes : 0.0;
  res.top1 = test.empty() ? 0.0 : 100.0 * correct / static_cast<double>(test.size());
  return res;
}

}  // namespace toponav::sim
