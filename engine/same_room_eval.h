#pragma once
/// @file
/// @brief Camera pairs for the same-room classifier built from a rendered panorama set, and their
/// scores: shared by `train localizer`, `eval-localizer` and `eval-perception` (which reports the
/// shipped same-room classifier's accuracy on its own panoramas, DESIGN.md's
/// `same_room_accuracy`).
#include <filesystem>
#include <vector>

#include "engine/room_classifier_data.h"
#include "engine/same_room_data.h"
#include "models/room_classifier.h"
#include "models/same_room.h"

namespace toponav::engine {

/// @brief Features of every panorama of `ps` (rendered from `dirs`; each building's folder is the
/// one named by its id) and balanced
/// pairs of each building drawn by `sampling` from `seed`. `buildings_used`: buildings that gave
/// at least one pair. @throws sim::Error when the set names a viewpoint the building lacks.
models::PairSet camera_pairs(const models::RoomClassifier& cnn, const engine::PanoramaSet& ps,
                             const std::vector<std::filesystem::path>& dirs, const engine::PairSampling& sampling,
                             uint64_t seed, int* buildings_used);

/// @brief Decisions at 0.5 against the labels, percent.
struct PairScores {
  double accuracy = 0.0, same_room_recall = 0.0, different_room_recall = 0.0;
  int same = 0, different = 0;  //!< pairs of each label
};
PairScores score_pairs(const models::SameRoomNet& net, const models::PairSet& data);

/// @brief The evaluation protocol of issue 6: balanced, same floor, within 10 m, 300 per label.
engine::PairSampling evaluation_sampling();

}  // namespace toponav::engine
