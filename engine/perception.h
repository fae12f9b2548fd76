#pragma once
/// @file
/// @brief Perception and localisation slots: room-type distributions of the current panorama and
/// of each candidate's view, and same-room scores of a new camera against earlier ones.
///
/// Ground truth (P*) gives one-hot distributions and true room membership. The noisy oracle is
/// the labelled stand-in for the learned classifiers: it observes a room type drawn from a
/// documented confusion matrix (docs/engine.md) — 70 % correct for every class, errors mostly
/// among similar types — and reports the posterior of that observation; it is seeded per
/// (episode seed, viewpoint), so a revisit sees the same thing.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/building.h"

namespace toponav::engine {

using ClassDistribution = std::vector<double>;  //!< size sim::kNumRegionCodes, sums to 1

/// @brief The confusion matrix of the noisy oracle: row = true code index, column = observed.
const std::vector<std::vector<double>>& noisy_confusion_matrix();
/// @brief Similarity groups the matrix confuses within ("lfnvr", "atS", ...).
const std::vector<std::string>& similarity_groups();

/// @brief What perception reports for one panorama (camera) or candidate view.
class Perception {
 public:
  virtual ~Perception() = default;
  /// @brief Distribution over room types of the panorama at viewpoint `vp`.
  virtual ClassDistribution classify(const sim::Building& b, int vp, uint64_t seed) const = 0;
  /// @brief Distribution over room types of the view from `from` towards candidate `to`: what
  /// the panorama shows in that direction — the viewpoints in line of sight (`visible`) within
  /// ±30° of the candidate's heading, each weighted by 1 / (1 + distance), the candidate itself
  /// always included. So a view down a hallway shows the kitchen at its end.
  virtual ClassDistribution classify_view(const sim::Building& b, int from, int to, uint64_t seed) const;
  /// @brief Scores in [0, 1] that camera at `vp` is in the same room as each of `others`.
  virtual std::vector<double> same_room(const sim::Building& b, int vp, const std::vector<int>& others,
                                        uint64_t seed) const = 0;
  /// @brief One viewpoint's room type as seen from `from` (a part of a view).
  virtual ClassDistribution observe(const sim::Building& b, int vp, int from, uint64_t seed) const = 0;
  /// @brief Implementation name for traces and metrics.json.
  virtual std::string name() const = 0;
  /// @brief True when it renders panoramas (so it cannot run on graph-only buildings).
  virtual bool needs_pixels() const { return false; }
};

std::unique_ptr<Perception> make_ground_truth_perception();
std::unique_ptr<Perception> make_noisy_oracle_perception();

/// @brief One-hot distribution of a code (uniform when the code is unknown).
ClassDistribution one_hot(char code);
/// @brief Code of the most probable class.
char argmax_code(const ClassDistribution& p);

}  // namespace toponav::engine
