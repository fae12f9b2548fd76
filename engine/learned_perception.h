#pragma once
/// @file
/// @brief The learned perception slot (the unstarred P): room types from the room classifier's
/// softmax on the observation's world-aligned panorama, same-room scores from the same-room MLP
/// on the cameras' classifier features and relative pose (models/same_room.h). It sees
/// observations only (engine/perception.h): no building, no labels.
///
/// The panorama is the simulator's world-aligned one (heading 0, 512×256:
/// sim::SimulatorConfig::world_panorama), so a viewpoint always gives the same output whatever
/// the agent's heading (a revisit adds no evidence; docs/engine.md). The view towards a candidate is the classifier on the panorama's
/// sector of ±45° around the candidate's heading, tiled four times round to a full-width image:
/// the classifier ends in a global average pool, so the tiled sector gives it that sector's
/// content at the scale it was trained on (a perspective crop would change the pixel scale and
/// projection; the candidate's own panorama is not observable from here).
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
#include "sim/render/panorama_renderer.h"

namespace toponav::engine {

/// @brief File name of the shipped same-room classifier inside resources/models/.
inline constexpr const char* kSameRoomFile = "same_room.tnw";

inline constexpr int kPerceptionPanoWidth = 512;   //!< px, rendered panorama
inline constexpr int kPerceptionPanoHeight = 256;  //!< px
inline constexpr double kViewHalfWidthDeg = 45.0;  //!< sector towards a candidate: ±this

/// @brief Renders the panorama at each of `viewpoints` (heading 0) and classifies them, in
/// batches of 16. `progress(done)` after each batch.
std::vector<RoomClassification> classify_viewpoints(const models::RoomClassifier& model,
                                                    const sim::PanoramaRenderer& renderer,
                                                    const sim::Building& b, const std::vector<int>& viewpoints,
                                                    const std::function<void(int)>& progress = {});

/// @brief A full-width image made of the ±kViewHalfWidthDeg sector of `pano` (rendered at heading
/// 0) around absolute heading `heading` (radians), repeated round.
sim::RenderOutput panorama_sector(const sim::RenderOutput& pano, double heading);

class LearnedPerception final : public Perception {
 public:
  LearnedPerception(std::shared_ptr<const models::RoomClassifier> classifier,
                    std::shared_ptr<const models::SameRoomNet> same_room, std::string label);
  CameraPercept perceive(const sim::Observation& o) const override;
  ClassDistribution view(const sim::Observation& o, const sim::Candidate& c) const override;
  std::vector<double> same_room(const CameraMemory& here, const std::vector<CameraMemory>& earlier) const override;
  std::string name() const override { return label_; }
  bool needs_pixels() const override { return true; }

 private:
  /// A viewpoint's world-aligned panorama is always the same image, so the networks' outputs are
  /// memoised by (building id, viewpoint id) — and views by (building, viewpoint, candidate) —
  /// for the life of this object: an eval classifies each viewpoint once, as before.
  using Key = std::pair<std::string, std::string>;
  const RoomClassification& camera(const sim::Observation& o) const;

  std::shared_ptr<const models::RoomClassifier> classifier_;
  std::shared_ptr<const models::SameRoomNet> same_room_;
  std::string label_;
  mutable std::mutex mu_;
  mutable std::map<Key, std::shared_ptr<const RoomClassification>> cameras_;
  mutable std::map<std::pair<Key, std::string>, ClassDistribution> views_;
};

/// @brief Loads both networks; the implementation's name says which files.
/// @throws models::Error "<file>: <what>" on a missing or corrupt weight file
std::shared_ptr<const Perception> load_learned_perception(const std::filesystem::path& classifier_file,
                                                          const std::filesystem::path& same_room_file);

}  // namespace toponav::engine
