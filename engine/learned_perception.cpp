#include "engine/learned_perception.h"

#include <algorithm>
#include <cmath>

#include "models/error.h"
#include "sim/error.h"
#include "sim/simulator.h"

namespace toponav::engine {
namespace {

sim::RenderOutput render(const sim::PanoramaRenderer& r, const sim::Building& b, int vp) {
  return r.render_panorama(b.nav.viewpoints[static_cast<size_t>(vp)].position.cast<float>(), 0.0,
                           kPerceptionPanoWidth, kPerceptionPanoHeight);
}

}  // namespace

std::vector<RoomClassification> classify_viewpoints(const models::RoomClassifier& model,
                                                    const sim::PanoramaRenderer& renderer, const sim::Building& b,
                                                    const std::vector<int>& viewpoints,
                                                    const std::function<void(int)>& progress) {
  std::vector<RoomClassification> out;
  constexpr size_t kBatch = 16;
  for (size_t i = 0; i < viewpoints.size(); i += kBatch) {
    std::vector<sim::RenderOutput> panos;
    for (size_t k = i; k < std::min(viewpoints.size(), i + kBatch); ++k) panos.push_back(render(renderer, b, viewpoints[k]));
    std::vector<const sim::RenderOutput*> ptrs;
    for (const auto& p : panos) ptrs.push_back(&p);
    for (auto& c : classify_panoramas(model, ptrs)) out.push_back(std::move(c));
    if (progress) progress(static_cast<int>(out.size()));
  }
  return out;
}

sim::RenderOutput panorama_sector(const sim::RenderOutput& pano, double heading) {
  const int w = pano.width, h = pano.height;
  const int half = static_cast<int>(std::lround(w * kViewHalfWidthDeg / 360.0));
  // Column x looks along relative heading ((x + 0.5) / W) · 2π − π (DESIGN.md); heading 0 render.
  double rel = std::remainder(heading, 2.0 * M_PI);
  const int centre = static_cast<int>(std::floor((rel + M_PI) / (2.0 * M_PI) * w));
  sim::RenderOutput out;
  out.width = w;
  out.height = h;
  out.rgb.resize(pano.rgb.size());
  const int span = 2 * half;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int src = (((centre - half + x % span) % w) + w) % w;
      const uint8_t* p = pano.rgb.data() + (static_cast<size_t>(y) * w + src) * 3;
      std::copy(p, p + 3, out.rgb.data() + (static_cast<size_t>(y) * w + x) * 3);
    }
  return out;
}

LearnedPerception::LearnedPerception(std::shared_ptr<const models::RoomClassifier> classifier,
                                     std::shared_ptr<const models::SameRoomNet> same_room, std::string label)
    : classifier_(std::move(classifier)), same_room_(std::move(same_room)), label_(std::move(label)) {
  if (same_room_->config().feature_dim != classifier_->feature_dim())
    throw models::Error(label_, "the same-room classifier expects " + std::to_string(same_room_->config().feature_dim) +
                                    " features per camera, the room classifier gives " +
                                    std::to_string(classifier_->feature_dim()));
}

const RoomClassification& LearnedPerception::camera(const sim::Observation& o) const {
  const Key key{o.building_id, o.viewpoint};
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = cameras_.find(key); it != cameras_.end()) return *it->second;
  }
  if (!o.world_panorama)
    throw sim::Error(o.building_id, "the learned perception needs panoramas; the observation at " + o.viewpoint + " has none");
  auto out = std::make_shared<const RoomClassification>(classify_panorama(*classifier_, o.world_panorama->get()));
  std::lock_guard<std::mutex> lock(mu_);
  return *cameras_.emplace(key, out).first->second;
}

CameraPercept LearnedPerception::perceive(const sim::Observation& o) const {
  const RoomClassification& c = camera(o);
  return {c.distribution, c.feature};
}

ClassDistribution LearnedPerception::view(const sim::Observation& o, const sim::Candidate& c) const {
  const auto key = std::make_pair(Key{o.building_id, o.viewpoint}, c.viewpoint);
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = views_.find(key); it != views_.end()) return it->second;
  }
  if (!o.world_panorama)
    throw sim::Error(o.building_id, "the learned perception needs panoramas; the observation at " + o.viewpoint + " has none");
  const ClassDistribution d = classify_panorama(*classifier_, panorama_sector(o.world_panorama->get(), c.heading)).distribution;
  std::lock_guard<std::mutex> lock(mu_);
  return views_.emplace(key, d).first->second;
}

std::vector<double> LearnedPerception::same_room(const CameraMemory& here, const std::vector<CameraMemory>& earlier) const {
  auto input = [](const CameraMemory& m) {
    return models::CameraInput{m.feature->data(),
                               {static_cast<float>(m.position.x()), static_cast<float>(m.position.y()),
                                static_cast<float>(m.position.z())}};
  };
  std::vector<models::CameraInput> in;
  for (const CameraMemory& m : earlier) in.push_back(input(m));
  return same_room_->scores(input(here), in);
}

std::shared_ptr<const Perception> load_learned_perception(const std::filesystem::path& classifier_file,
                                                          const std::filesystem::path& same_room_file) {
  auto cnn = std::make_shared<const models::RoomClassifier>(models::RoomClassifier::load(classifier_file));
  auto mlp = std::make_shared<const models::SameRoomNet>(models::SameRoomNet::load(same_room_file));
  models::check_feature_source(*mlp, same_room_file, classifier_file);
  const std::string label = "learned (room classifier " + classifier_file.filename().string() + ", same-room " +
                            same_room_file.filename().string() + " " +
                            models::pose_input_name(mlp->config().pose) + " pose)";
  return std::make_shared<const LearnedPerception>(std::move(cnn), std::move(mlp), label);
}

}  // namespace toponav::engine
