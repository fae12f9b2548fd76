#include "engine/learned_perception.h"

#include <algorithm>
#include <cmath>

#include "models/error.h"
#include "models/weights_io.h"
#include "sim/error.h"
#include "engine/view_features.h"
#include "sim/simulator.h"

namespace toponav::engine {
bool reads_fine_rows(const models::ViewNet& net, int feature_dim, int fine_dim, const std::string& where) {
  const int w = net.config().input_dim;
  if (w == view_row_dim(feature_dim)) return false;
  if (fine_dim > 0 && w == view_row_dim(feature_dim, fine_dim)) return true;
  throw models::Error(where, "the view model reads rows of " + std::to_string(w) + " values, the room classifier's feature maps give " +
                                 std::to_string(view_row_dim(feature_dim)) +
                                 (fine_dim > 0 ? " (or " + std::to_string(view_row_dim(feature_dim, fine_dim)) + " with the finer map)"
                                               : " (no finer map given)"));
}

std::vector<ClassDistribution> classify_views(const models::ViewNet& net, const FeatureMap& map,
                                              const std::vector<sim::Candidate>& candidates, const FeatureMap* fine) {
  if (candidates.empty()) return {};
  const bool use_fine = reads_fine_rows(net, map.channels, fine ? fine->channels : 0, "view model");
  const int dim = net.config().input_dim, n = static_cast<int>(candidates.size());
  models::Tensor rows({n, dim});
  for (int i = 0; i < n; ++i) {
    const sim::Candidate& c = candidates[static_cast<size_t>(i)];
    float* row = rows.data.data() + static_cast<size_t>(i) * dim;
    if (use_fine) view_row(map, *fine, c.heading, c.elevation, c.distance, row);
    else view_row(map, c.heading, c.elevation, c.distance, row);
  }
  const models::Tensor p = net.probabilities(rows);
  std::vector<ClassDistribution> out;
  for (int i = 0; i < n; ++i) out.push_back(to_region_distribution(net.classes(), p.data.data() + static_cast<size_t>(i) * p.dim(1)));
  return out;
}

LearnedPerception::LearnedPerception(std::shared_ptr<const models::RoomClassifier> classifier,
                                     std::shared_ptr<const models::SameRoomNet> same_room,
                                     std::shared_ptr<const models::ViewNet> views, std::string label, size_t memo_bytes)
    : classifier_(std::move(classifier)), same_room_(std::move(same_room)), views_net_(std::move(views)), label_(std::move(label)),
      memo_limit_(memo_bytes) {
  if (same_room_->config().feature_dim != classifier_->feature_dim())
    throw models::Error(label_, "the same-room classifier expects " + std::to_string(same_room_->config().feature_dim) +
                                    " features per camera, the room classifier gives " +
                                    std::to_string(classifier_->feature_dim()));
  if (same_room_->config().appearance_dim != 0 && same_room_->config().appearance_dim != kAppearanceDim)
    throw models::Error(label_, "the same-room classifier compares " + std::to_string(same_room_->config().appearance_dim) +
                                    " colour numbers per camera, the perception gives " + std::to_string(kAppearanceDim));
  reads_fine_rows(*views_net_, classifier_->feature_dim(), classifier_->config().fine_dim(), label_);
}

std::pair<int, int> LearnedPerception::panorama_size() const {
  return {classifier_->config().render_width, classifier_->config().render_height};
}

LearnedPerception::Made LearnedPerception::make(const sim::Observation& o) const {
  const Key key{o.building_id, o.viewpoint};
  if (!o.world_panorama)
    throw sim::Error(o.building_id, "the learned perception needs panoramas; the observation at " + o.viewpoint + " has none");
  const sim::RenderOutput& pano = o.world_panorama->get();
  if (std::make_pair(pano.width, pano.height) != panorama_size())
    throw sim::Error(o.building_id, "the learned perception reads " + std::to_string(panorama_size().first) + "x" +
                                        std::to_string(panorama_size().second) + " panoramas (its classifier was trained on them); got " +
                                        std::to_string(pano.width) + "x" + std::to_string(pano.height));
  RoomClassification c = classify_panorama(*classifier_, pano);
  Made made;
  made.views = classify_views(*views_net_, c.map, o.candidates, &c.fine_map);
  c.map = {};  // the views are made; the maps are not kept
  c.fine_map = {};
  made.camera = std::make_shared<const RoomClassification>(std::move(c));

  const auto entry_bytes = [&] { return key.first.size() + key.second.size() + 96; };  // a map node, roughly
  size_t bytes = entry_bytes() + sizeof(RoomClassification) + made.camera->distribution.size() * sizeof(double) +
                 (made.camera->feature.size() + made.camera->appearance.size()) * sizeof(float);
  for (size_t i = 0; i < made.views.size(); ++i)
    bytes += entry_bytes() + o.candidates[i].viewpoint.size() + sizeof(ClassDistribution) + made.views[i].size() * sizeof(double);
  std::lock_guard<std::mutex> lock(mu_);
  if (cameras_.count(key)) return made;  // another thread made it meanwhile (the same values)
  if (memo_bytes_ + bytes > memo_limit_) {  // full: start again (holders keep their shared_ptr)
    cameras_.clear();
    views_.clear();
    memo_bytes_ = 0;
  }
  memo_bytes_ += bytes;
  for (size_t i = 0; i < made.views.size(); ++i) views_.emplace(std::make_pair(key, o.candidates[i].viewpoint), made.views[i]);
  cameras_.emplace(key, made.camera);
  return made;
}

std::shared_ptr<const RoomClassification> LearnedPerception::camera(const sim::Observation& o) const {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = cameras_.find(Key{o.building_id, o.viewpoint}); it != cameras_.end()) return it->second;
  }
  return make(o).camera;
}

CameraPercept LearnedPerception::perceive(const sim::Observation& o) const {
  const std::shared_ptr<const RoomClassification> c = camera(o);
  return {c->distribution, c->feature, c->appearance};
}

ClassDistribution LearnedPerception::view(const sim::Observation& o, const sim::Candidate& c) const {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = views_.find(std::make_pair(Key{o.building_id, o.viewpoint}, c.viewpoint)); it != views_.end())
      return it->second;
  }
  const Made made = make(o);  // the views of all of o's candidates (memoised again)
  for (size_t i = 0; i < o.candidates.size(); ++i)
    if (o.candidates[i].viewpoint == c.viewpoint) return made.views[i];
  throw sim::Error(o.building_id, "candidate " + c.viewpoint + " is not a candidate of the observation at " + o.viewpoint);
}

std::vector<double> LearnedPerception::same_room(const CameraMemory& here, const std::vector<CameraMemory>& earlier) const {
  auto input = [](const CameraMemory& m) {
    return models::CameraInput{m.feature->data(),
                               {static_cast<float>(m.position.x()), static_cast<float>(m.position.y()),
                                static_cast<float>(m.position.z())},
                               m.appearance && !m.appearance->empty() ? m.appearance->data() : nullptr};
  };
  std::vector<models::CameraInput> in;
  for (const CameraMemory& m : earlier) in.push_back(input(m));
  return same_room_->scores(input(here), in);
}

std::shared_ptr<const Perception> load_learned_perception(const std::filesystem::path& classifier_file,
                                                          const std::filesystem::path& same_room_file,
                                                          const std::filesystem::path& view_file, size_t memo_bytes) {
  auto cnn = std::make_shared<const models::RoomClassifier>(models::RoomClassifier::load(classifier_file));
  auto mlp = std::make_shared<const models::SameRoomNet>(models::SameRoomNet::load(same_room_file));
  models::check_feature_source(*mlp, same_room_file, classifier_file);
  auto views = std::make_shared<const models::ViewNet>(models::ViewNet::load(view_file));
  models::check_feature_source(views->feature_source(), view_file, classifier_file);
  // each file with its checksum (as the predictor's slot): a run resumed, merged or compared with
  // other weights under the same names is told apart
  const std::string label = "learned (room classifier " + models::weights_label(classifier_file) + ", same-room " + models::weights_label(same_room_file) + " " +
                            models::pose_input_name(mlp->config().pose) +
                            (mlp->config().appearance_dim ? " pose and colours" : " pose") + ", views " + models::weights_label(view_file) + ")";
  return std::make_shared<const LearnedPerception>(std::move(cnn), std::move(mlp), std::move(views), label, memo_bytes);
}

}  // namespace toponav::engine
