#include "engine/room_classifier_input.h"

#include <algorithm>

#include "models/error.h"
#include "sim/region_codes.h"

namespace toponav::engine {

std::vector<int> box_sums(const sim::RenderOutput& pano, int w, int h) {
  if (w < 1 || h < 1 || pano.width < w || pano.height < h || pano.width % w != 0 || pano.height % h != 0 ||
      pano.rgb.size() != static_cast<size_t>(pano.width) * pano.height * 3)
    throw models::Error("room classifier input", "panorama " + std::to_string(pano.width) + "x" +
                                                     std::to_string(pano.height) + " is not a multiple of the input " +
                                                     std::to_string(w) + "x" + std::to_string(h));
  const int fx = pano.width / w, fy = pano.height / h;
  std::vector<int> out(static_cast<size_t>(3) * h * w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < fy; ++dy) {
        const uint8_t* p = pano.rgb.data() + (static_cast<size_t>(y * fy + dy) * pano.width + x * fx) * 3;
        for (int dx = 0; dx < fx; ++dx, p += 3) sum[0] += p[0], sum[1] += p[1], sum[2] += p[2];
      }
      for (int c = 0; c < 3; ++c) out[(static_cast<size_t>(c) * h + y) * w + x] = sum[c];
    }
  return out;
}

void write_panorama_input(const sim::RenderOutput& pano, models::Tensor& batch, int index, int roll) {
  const int h = batch.dim(2), w = batch.dim(3);
  const std::vector<int> sums = box_sums(pano, w, h);
  const float norm = 1.0f / (255.0f * (pano.width / w) * (pano.height / h) * models::kInputScale);
  const float offset = models::kInputMean / models::kInputScale;
  float* out = batch.data.data() + static_cast<size_t>(index) * 3 * h * w;
  roll = ((roll % w) + w) % w;
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        out[(static_cast<size_t>(c) * h + y) * w + (x + roll) % w] = sums[(static_cast<size_t>(c) * h + y) * w + x] * norm - offset;
}

models::Tensor panorama_input(const sim::RenderOutput& pano, const models::RoomClassifierConfig& config) {
  models::Tensor t({1, 3, config.height, config.width});
  write_panorama_input(pano, t, 0);
  return t;
}

std::vector<float> panorama_appearance(const models::Tensor& batch, int index) {
  if (batch.rank() != 4 || batch.dim(1) != 3 || batch.dim(2) < 5 || index < 0 || index >= batch.dim(0))
    throw models::Error("panorama appearance", "needs image " + std::to_string(index) + " of a [N, 3, H >= 5, W] batch, got " +
                                                   models::shape_string(batch.shape));
  const int h = batch.dim(2), w = batch.dim(3);
  const float* img = batch.data.data() + static_cast<size_t>(index) * 3 * h * w;
  const auto median = [&](int c, int y0, int y1) {
    std::vector<float> v;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) v.push_back(img[(static_cast<size_t>(c) * h + y) * w + x] * models::kInputScale + models::kInputMean);
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const int floor0 = h - std::max(1, h / 5), wall0 = static_cast<int>(0.4 * h), wall1 = std::max(wall0 + 1, static_cast<int>(0.6 * h));
  std::vector<float> a;
  for (int c = 0; c < 3; ++c) a.push_back(median(c, floor0, h));
  for (int c = 0; c < 3; ++c) a.push_back(median(c, wall0, wall1));
  return a;
}

FeatureMap feature_map_of(const models::Tensor& maps, int i) {
  FeatureMap m;
  m.channels = maps.dim(1);
  m.rows = maps.dim(2);
  m.cols = maps.dim(3);
  const size_t n = static_cast<size_t>(m.channels) * m.rows * m.cols;
  m.data.assign(maps.data.begin() + static_cast<long>(i * n), maps.data.begin() + static_cast<long>((i + 1) * n));
  return m;
}

ClassDistribution to_region_distribution(const std::string& classes, const float* probs) {
  ClassDistribution d(sim::kNumRegionCodes, 0.0);
  for (size_t j = 0; j < classes.size(); ++j)
    if (const auto i = sim::region_code_index(classes[j])) d[static_cast<size_t>(*i)] += probs[j];
  return d;
}

ClassDistribution to_region_distribution(const models::RoomClassifier& model, const float* probs) {
  return to_region_distribution(model.classes(), probs);
}

std::vector<RoomClassification> classify_panoramas(const models::RoomClassifier& model,
                                                   const std::vector<const sim::RenderOutput*>& panos) {
  if (panos.empty()) return {};
  const auto& c = model.config();
  models::Tensor batch({static_cast<int>(panos.size()), 3, c.height, c.width});
  for (size_t i = 0; i < panos.size(); ++i) write_panorama_input(*panos[i], batch, static_cast<int>(i));
  const models::RoomClassifierOutput out = model.forward(batch);
  const models::Tensor p = models::RoomClassifier::softmax(out.logits);
  std::vector<RoomClassification> res(panos.size());
  const int C = model.num_classes(), F = model.feature_dim();
  for (size_t i = 0; i < panos.size(); ++i) {
    res[i].distribution = to_region_distribution(model, p.data.data() + i * C);
    res[i].feature.assign(out.features.data.begin() + static_cast<long>(i * F),
                          out.features.data.begin() + static_cast<long>((i + 1) * F));
    res[i].map = feature_map_of(out.map, static_cast<int>(i));
    if (out.fine_map.rank() == 4) res[i].fine_map = feature_map_of(out.fine_map, static_cast<int>(i));
    res[i].appearance = panorama_appearance(batch, static_cast<int>(i));
  }
  return res;
}

RoomClassification classify_panorama(const models::RoomClassifier& model, const sim::RenderOutput& pano) {
  return classify_panoramas(model, {&pano}).front();
}

}  // namespace toponav::engine
