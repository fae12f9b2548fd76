#pragma once
/// @file
/// @brief The learned perception slot (the unstarred P): room types from the room classifier's
/// softmax on the observation's world-aligned panorama, same-room scores from the same-room MLP
/// on the cameras' classifier features and relative pose (models/same_room.h). It sees
/// observations only (engine/perception.h): no building, no labels.
///
/// The panorama is the simulator's world-aligned one (heading 0, 512×256:
/// sim::SimulatorConfig::world_panorama), so a viewpoint always gives the same output whatever
/// the agent's heading (a revisit adds no evidence; docs/engine.md). The view towards a candidate
/// is the view model (models/view_net.h) on the classifier's feature map of that panorama pooled
/// around the candidate's heading (engine/view_features.h), trained on what the view towards a
/// candidate shows (its viewpoint's room type, or the types of its view cone): it names where the
/// candidate leads, not the room the agent stands in. One classifier pass per viewpoint serves the camera and all its views.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "engine/perception.h"
#include "engine/room_classifier_input.h"
#include "models/room_classifier.h"
#include "models/same_room.h"
#include "models/view_net.h"
#include "sim/render/panorama_renderer.h"

namespace toponav::engine {

/// @brief File name of the shipped same-room classifier inside resources/models/.
inline constexpr const char* kSameRoomFile = "same_room.tnw";
/// @brief File name of the shipped view model inside resources/models/.
inline constexpr const char* kViewModelFile = "view.tnw";

class LearnedPerception final : public Perception {
 public:
  /// @throws models::Error when the networks' widths or classes do not fit together
  /// @param memo_bytes bound of the memo of network outputs (below): when a new viewpoint would
  /// take it past this, the memo is emptied and refills (outputs are recomputed, the same bytes).
  LearnedPerception(std::shared_ptr<const models::RoomClassifier> classifier,
                    std::shared_ptr<const models::SameRoomNet> same_room, std::shared_ptr<const models::ViewNet> views,
                    std::string label, size_t memo_bytes = kDefaultMemoBytes);
  static constexpr size_t kDefaultMemoBytes = size_t{256} << 20;
  CameraPercept perceive(const sim::Observation& o) const override;
  ClassDistribution view(const sim::Observation& o, const sim::Candidate& c) const override;
  std::vector<double> same_room(const CameraMemory& here, const std::vector<CameraMemory>& earlier) const override;
  std::string name() const override { return label_; }
  bool needs_pixels() const override { return true; }
  /// The classifier's render size (models::RoomClassifierConfig::render_width/height).
  std::pair<int, int> panorama_size() const override;

 private:
  /// A viewpoint's world-aligned panorama is always the same image, so the networks' outputs are
  /// memoised by (building id, viewpoint id) — and views by (building, viewpoint, candidate) —
  /// up to memo_bytes: an eval classifies each viewpoint once while the memo holds them all. The views of
  /// all the observation's candidates are made with the camera (the feature map is not kept).
  using Key = std::pair<std::string, std::string>;
  struct Made {
    std::shared_ptr<const RoomClassification> camera;
    std::vector<ClassDistribution> views;  //!< one per candidate of the observation
  };
  /// Runs the networks on `o` and memoises the outputs (emptying the memo first when full).
  Made make(const sim::Observation& o) const;
  std::shared_ptr<const RoomClassification> camera(const sim::Observation& o) const;

  std::shared_ptr<const models::RoomClassifier> classifier_;
  std::shared_ptr<const models::SameRoomNet> same_room_;
  std::shared_ptr<const models::ViewNet> views_net_;
  std::string label_;
  mutable std::mutex mu_;
  mutable std::map<Key, std::shared_ptr<const RoomClassification>> cameras_;
  mutable std::map<std::pair<Key, std::string>, ClassDistribution> views_;
  size_t memo_limit_;
  mutable size_t memo_bytes_ = 0;  //!< what cameras_ and views_ hold, approximately
};

/// @brief The views of `map`'s candidates as region-code distributions (one row per candidate).
/// A net whose input width is a fine row's (engine/view_features.h) also reads `fine`.
/// @throws models::Error when the net reads neither layout of these maps
std::vector<ClassDistribution> classify_views(const models::ViewNet& net, const FeatureMap& map,
                                              const std::vector<sim::Candidate>& candidates, const FeatureMap* fine = nullptr);

/// @brief True when `net` reads fine rows of a classifier with feature widths F and F'
/// (false: coarse rows). @throws models::Error when it reads neither.
bool reads_fine_rows(const models::ViewNet& net, int feature_dim, int fine_dim, const std::string& where);

/// @brief Loads the three networks; the implementation's name says which files.
/// @throws models::Error "<file>: <what>" on a missing or corrupt weight file, or one trained on
/// another room classifier's features
std::shared_ptr<const Perception> load_learned_perception(const std::filesystem::path& classifier_file,
                                                          const std::filesystem::path& same_room_file,
                                                          const std::filesystem::path& view_file,
                                                          size_t memo_bytes = LearnedPerception::kDefaultMemoBytes);

}  // namespace toponav::engine
