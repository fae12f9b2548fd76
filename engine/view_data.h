#pragma once
/// @file
/// @brief Labelled views towards candidates for the view model: for every panorama of a
/// panorama set (engine/room_classifier_data.h), one row per navigable neighbour of its viewpoint
/// whose region type is a class, labelled with that type (engine/view_features.h makes the row
/// from the room classifier's feature map; the hop's heading, elevation and distance as the
/// simulator gives them).
#include <cstdint>
#include <filesystem>
#include <vector>

#include "engine/room_classifier_data.h"
#include "models/room_classifier.h"
#include "models/view_net.h"

namespace toponav::engine {

/// @brief What the rows and targets are.
struct ViewSampleOptions {
  bool fine = false;  //!< fine rows: also the classifier's map of the stage before the last
  bool cone = false;  //!< soft targets: the room types of the candidate's view cone
                      //!< (engine::view_cone, the oracles' own), besides the labels
};

struct ViewSamples {
  models::ViewSet set;
  std::vector<uint8_t> other_room;  //!< per row: the candidate lies in another region than the camera
  int buildings = 0;                //!< buildings that gave at least one row
};

/// @brief Rows of every candidate of every panorama of `ps` (its first image size), features
/// from `cnn`; labels index `classes` (codes outside it are skipped).
/// @throws sim::Error when a building of the set is in none of `dirs`.
/// With `options.cone`, set.targets holds per row the cone's type weights over `classes` (types
/// outside them dropped; the label alone when none is left).
ViewSamples view_samples(const models::RoomClassifier& cnn, const PanoramaSet& ps,
                         const std::vector<std::filesystem::path>& dirs, const std::string& classes,
                         const ViewSampleOptions& options = {});

}  // namespace toponav::engine
