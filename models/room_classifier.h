#pragma once
/// @file
/// @brief The room classifier: a small CNN on equirectangular panoramas whose softmax is the
/// camera node's room-type distribution and whose penultimate activations (after global
/// average pooling) are the camera node's feature (the paper's Perception section).
///
/// Knows nothing of buildings or renderers: the panorama → tensor conversion lives in
/// engine/room_classifier_input.h. docs/perception.md describes training and results.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "models/autograd.h"
#include "models/batch_norm.h"
#include "models/conv.h"
#include "models/layers.h"

namespace toponav::models {

/// @brief The region codes the shipped classifier predicts, in output order (MP3D one-letter
/// codes): the 19 codes with >= 1 % of the default train set's labelled panoramas; the rarer
/// g, r, t, u, w (< 40 panoramas, <= 14 rooms each) are not predicted
/// (docs/perception.md, "Classes"); a model's own list is `RoomClassifier::classes()`, which is
/// read from its weight file and is what callers must use.
inline constexpr const char* kDefaultRoomClasses = "abcdefhjklmnopsvyzS";

/// @brief Architecture of a room classifier (stored in its weight file).
struct RoomClassifierConfig {
  int width = 128;                          //!< input columns, px (panoramas are 2:1)
  int height = 64;                          //!< input rows, px
  std::vector<int> channels{16, 32, 64, 128};  //!< one stage per entry: conv 3×3 + BatchNorm + ReLU,
                                               //!< then 2×2 max pool after every stage but the last
  std::string classes = kDefaultRoomClasses;   //!< region codes, one char per output, in order
  int stem_stride = 1;                         //!< stride of the first conv (2 halves the cost of every later stage)
  /// The panorama size the training images were rendered at before the box filter down to
  /// width × height (an integer multiple of it): what every user of the model must render, so it
  /// sees the pixel statistics it was trained on. Files without 'config.render_size' were
  /// rendered at 512×256.
  int render_width = 512, render_height = 256;

  int num_classes() const { return static_cast<int>(classes.size()); }
  int feature_dim() const { return channels.empty() ? 0 : channels.back(); }  //!< F
  /// F': channels of RoomClassifierOutput::fine_map (0 for a one-stage net).
  int fine_dim() const { return channels.size() < 2 ? 0 : channels[channels.size() - 2]; }
};

/// @brief Outputs of a forward pass over N images.
struct RoomClassifierOutput {
  Tensor logits;    //!< [N, C], C = config().num_classes()
  Tensor features;  //!< [N, F], F = config().feature_dim(): the camera node feature
  Tensor map;       //!< [N, F, h, w]: the last stage's activations before the average pool
                    //!< (column j looks along the panorama's columns j·W/w … (j+1)·W/w)
  Tensor fine_map;  //!< [N, F', 2h, 2w]: the stage before the last, before its max pool (empty
                    //!< for a one-stage net): twice the angular resolution of `map`
};

/// @brief Input pixel normalisation: value = (byte / 255 − kInputMean) / kInputScale, per channel.
inline constexpr float kInputMean = 0.5f;
inline constexpr float kInputScale = 0.25f;

/// @brief The CNN: stages of conv 3×3 (padding 1; the first with stem_stride) + BatchNorm + ReLU (+ max pool 2×2), global
/// average pool → feature [N, F], Linear → logits [N, C].
class RoomClassifier {
 public:
  /// @brief Fresh weights drawn from `seed`. @throws Error on an invalid config.
  explicit RoomClassifier(RoomClassifierConfig config, uint64_t seed = 0);
  /// @brief Reads config and weights from a weight file. @throws Error ("<file>: <what>") on any
  /// unreadable, corrupt or mismatched file.
  static RoomClassifier load(const std::filesystem::path& file);
  /// @brief Writes config and weights atomically.
  void save(const std::filesystem::path& file) const;

  const RoomClassifierConfig& config() const { return config_; }
  const std::string& classes() const { return config_.classes; }
  int num_classes() const { return config_.num_classes(); }
  int feature_dim() const { return config_.feature_dim(); }

  /// @brief Inference (BatchNorm in eval mode): images [N, 3, height, width], normalised as
  /// kInputMean / kInputScale say. @throws Error on a wrong shape.
  RoomClassifierOutput forward(const Tensor& images) const;
  /// @brief Row-wise softmax of logits [N, C] → probabilities [N, C].
  static Tensor softmax(const Tensor& logits);

  /// @brief Training forward pass (BatchNorm on batch statistics, running estimates updated).
  struct Graph {
    Var logits, features;
  };
  Graph forward_train(const Var& images);

  /// @brief Trainable parameters and BatchNorm running estimates (the weight file's tensors,
  /// without the config entries).
  NamedParams params() const;

 private:
  /// The last stage's activations (eval mode); `before_last`, when given, receives the stage
  /// before the last's activations before its pool.
  Var map_eval(const Var& x, Var* before_last = nullptr) const;
  RoomClassifierConfig config_;
  std::vector<Conv2d> convs_;
  std::vector<BatchNorm> norms_;
  Linear head_;
};

}  // namespace toponav::models
