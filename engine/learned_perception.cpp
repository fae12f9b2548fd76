#include "engine/learned_perception.h"

#include <algorithm>
#include <cmath>

#include "models/error.h"
#include "sim/error.h"
#include "sim/simulator.h"

namespace toponav::engine {
namespace {

models::CameraInput camera_input(const RoomClassification& c, const sim::Viewpoint& v) {
  return {c.feature.data(),
          {static_cast<float>(v.position.x()), static_cast<float>(v.position.y()), static_cast<float>(v.position.z())}};
}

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

LearnedPerception::BuildingCache& LearnedPerception::cache_of(const sim::Building& b) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto& c = buildings_[b.id];
  if (!c) c = std::make_unique<BuildingCache>();
  BuildingCache& cache = *c;
  return cache;
}

std::shared_ptr<const sim::RenderOutput> LearnedPerception::panorama(const sim::Building& b, int vp) const {
  BuildingCache& c = cache_of(b);
  std::call_once(c.renderer_once, [&] {
    if (!b.has_geometry()) throw sim::Error(b.id, "the learned perception needs panoramas; this building is graph-only");
    sim::RenderConfig rc;
    rc.threads = 1;  // eval runs one agent per core already
    c.renderer = std::make_unique<sim::PanoramaRenderer>(b, rc);
  });
  {
    std::lock_guard<std::mutex> lock(c.mu);
    if (c.pano_vp == vp) return c.pano;
  }
  auto pano = std::make_shared<const sim::RenderOutput>(render(*c.renderer, b, vp));
  std::lock_guard<std::mutex> lock(c.mu);
  c.pano_vp = vp;
  c.pano = pano;
  return pano;
}

std::shared_ptr<const RoomClassification> LearnedPerception::camera(const sim::Building& b, int vp) const {
  BuildingCache& c = cache_of(b);
  {
    std::lock_guard<std::mutex> lock(c.mu);
    if (auto it = c.cameras.find(vp); it != c.cameras.end()) return it->second;
  }
  auto out = std::make_shared<const RoomClassification>(classify_panorama(*classifier_, *panorama(b, vp)));
  std::lock_guard<std::mutex> lock(c.mu);
  return c.cameras.emplace(vp, out).first->second;
}

ClassDistribution LearnedPerception::classify(const sim::Building& b, int vp, uint64_t) const {
  return camera(b, vp)->distribution;
}

ClassDistribution LearnedPerception::classify_view(const sim::Building& b, int from, int to, uint64_t) const {
  BuildingCache& c = cache_of(b);
  {
    std::lock_guard<std::mutex> lock(c.mu);
    if (auto it = c.views.find({from, to}); it != c.views.end()) return it->second;
  }
  const double heading = sim::heading_between(b.nav.viewpoints[static_cast<size_t>(from)].position,
                                              b.nav.viewpoints[static_cast<size_t>(to)].position);
  const ClassDistribution d = classify_panorama(*classifier_, panorama_sector(*panorama(b, from), heading)).distribution;
  std::lock_guard<std::mutex> lock(c.mu);
  return c.views.emplace(std::make_pair(from, to), d).first->second;
}

ClassDistribution LearnedPerception::observe(const sim::Building& b, int vp, int from, uint64_t seed) const {
  return from < 0 ? classify(b, vp, seed) : classify_view(b, from, vp, seed);
}

std::vector<double> LearnedPerception::same_room(const sim::Building& b, int vp, const std::vector<int>& others,
                                                 uint64_t) const {
  const auto here = camera(b, vp);
  std::vector<std::shared_ptr<const RoomClassification>> keep;
  std::vector<models::CameraInput> in;
  for (int o : others) {
    keep.push_back(camera(b, o));
    in.push_back(camera_input(*keep.back(), b.nav.viewpoints[static_cast<size_t>(o)]));
  }
  return same_room_->scores(camera_input(*here, b.nav.viewpoints[static_cast<size_t>(vp)]), in);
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
