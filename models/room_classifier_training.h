#pragma once
/// @file
/// @brief Training and scoring of the room classifier on labelled image sets held in memory.
///
/// Images are stored as box-filter sums (uint16 per channel and pixel, `box` source pixels per
/// output pixel), so a batch converts to exactly the floats engine::write_panorama_input gives
/// for the same panorama. Augmentation: a random cyclic column shift (a heading change of an
/// equirectangular panorama) and an optional left–right mirror.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "models/room_classifier.h"

namespace toponav::models {

/// @brief Labelled images of one size.
struct ImageSet {
  int width = 0, height = 0;   //!< px
  int box = 1;                 //!< source pixels summed into one stored value
  std::vector<uint16_t> sums;  //!< [N, 3, height, width] box sums of 8-bit sRGB
  std::vector<int> labels;     //!< [N] class index into the model's class list

  int size() const { return static_cast<int>(labels.size()); }
  size_t image_values() const { return static_cast<size_t>(3) * width * height; }
  /// Image `i` into `batch` [B, 3, height, width] slot `slot`, columns shifted by `roll`,
  /// mirrored left–right when `flip`.
  void write(int i, Tensor& batch, int slot, int roll = 0, bool flip = false) const;
};

enum class RoomLoss { kFocal, kCrossEntropy };

/// @brief Optimisation settings (docs/perception.md gives the shipped values).
struct RoomTrainConfig {
  int epochs = 12;
  int batch = 32;
  float lr = 2e-3f;              //!< Adam step; cosine decay to 5 % over the run
  float weight_decay = 1e-4f;    //!< decoupled
  RoomLoss loss = RoomLoss::kFocal;
  float gamma = 0.5f;            //!< focal loss γ (the paper's)
  float class_weight_power = 0.5f;  //!< class weight ∝ (mean count / count)^power; 0 = unweighted
  bool roll = true;              //!< random heading per sample and epoch
  bool flip = true;              //!< random mirror
  uint64_t seed = 0;             //!< shuffling and augmentation (the model has its own seed)
};

/// @brief What a run produced.
struct RoomTrainLog {
  std::vector<float> batch_loss;   //!< every batch, in order
  std::vector<float> epoch_loss;   //!< mean per epoch
  std::vector<float> epoch_acc;    //!< training top-1 (augmented, batch statistics), percent
  double seconds = 0.0;            //!< wall time of the optimisation
  double images_per_second = 0.0;
};

/// @brief Called after each epoch (1-based) with the log so far.
using RoomTrainProgress = std::function<void(int epoch, const RoomTrainLog&)>;

/// @brief Trains `model` on `data` in place. Deterministic given the seeds (any thread count).
RoomTrainLog train_room_classifier(RoomClassifier& model, const ImageSet& data, const RoomTrainConfig& config,
                                   const RoomTrainProgress& progress = {});

/// @brief Scores of a model on an image set.
struct RoomScores {
  std::vector<std::vector<int>> confusion;  //!< [true][predicted] counts
  std::vector<int> count, top1, top5;       //!< per class
  /// Mean over classes with count > 0 of per-class recall, percent.
  double class_avg_top1() const;
  double class_avg_top5() const;
  double overall_top1() const;  //!< over all images, percent
};

/// @brief Evaluates in batches (BatchNorm in eval mode, no augmentation).
RoomScores score_room_classifier(const RoomClassifier& model, const ImageSet& data, int batch = 64);

}  // namespace toponav::models
