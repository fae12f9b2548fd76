#pragma once
/// @file
/// @brief From rendered panoramas to room-classifier inputs and back to region-code
/// distributions: the glue between sim::PanoramaRenderer and models::RoomClassifier.
#include <cstdint>
#include <vector>

#include "engine/perception.h"
#include "models/room_classifier.h"
#include "sim/render/panorama_renderer.h"

namespace toponav::engine {

/// @brief File name of the shipped room classifier inside resources/models/ (app::resources_dir()).
inline constexpr const char* kRoomClassifierFile = "room_classifier.tnw";

/// @brief The panorama's RGB box-filtered to width × height as sums of 8-bit values, planar
/// [3, height, width] (each value sums (pano.width / width) · (pano.height / height) pixels). The
/// one filter behind write_panorama_input (inference) and the training sets' stored sums.
/// @throws models::Error when the panorama is not an integer multiple of width × height.
std::vector<int> box_sums(const sim::RenderOutput& pano, int width, int height);

/// @brief Writes the panorama's RGB, box-filtered to width × height and normalised
/// (models::kInputMean / kInputScale), into image `index` of `batch` [N, 3, height, width].
/// The source size must be an integer multiple of width × height (512×256 → 128×64 averages
/// 4×4 blocks). `roll` shifts the columns cyclically by that many output pixels (a heading
/// change of roll · 360° / width; positive = the view turns left, content moves right).
/// @throws models::Error on a size mismatch.
void write_panorama_input(const sim::RenderOutput& pano, models::Tensor& batch, int index, int roll = 0);

/// @brief A [1, 3, H, W] tensor of one panorama for `config`'s input size.
models::Tensor panorama_input(const sim::RenderOutput& pano, const models::RoomClassifierConfig& config);

/// @brief The classifier's last feature map of one panorama: [channels, rows, cols], column j
/// looking along the panorama's columns j·W/cols … (j+1)·W/cols (heading 0 render).
struct FeatureMap {
  int channels = 0, rows = 0, cols = 0;
  std::vector<float> data;
  float at(int c, int y, int x) const { return data[(static_cast<size_t>(c) * rows + y) * cols + x]; }
};

/// @brief Colour numbers of a panorama per camera (kAppearanceDim).
inline constexpr int kAppearanceDim = 6;

/// @brief A panorama's colours as the same-room classifier compares them: the per-channel median
/// sRGB (0..1) of the floor band (the bottom fifth of the rows) and of the wall band (rows 0.4–0.6
/// of the height), read from image `index` of a classifier input batch [N, 3, H, W] (so training
/// and inference read the same numbers). Heading-free: every column counts alike.
std::vector<float> panorama_appearance(const models::Tensor& batch, int index);

/// @brief One camera's perception output.
struct RoomClassification {
  ClassDistribution distribution;  //!< over all sim::kNumRegionCodes codes; 0 for codes the model lacks
  std::vector<float> feature;      //!< [F] penultimate activations (the camera node feature)
  std::vector<float> appearance;   //!< [kAppearanceDim] panorama_appearance of the input
  FeatureMap map;                  //!< what `feature` averages: the views towards candidates read it
  FeatureMap fine_map;             //!< the stage before the last (twice the columns): fine view models read it
};

/// @brief Image `i`'s map of a forward pass's `map` [N, F, h, w].
FeatureMap feature_map_of(const models::Tensor& maps, int i);

/// @brief Runs the classifier on one rendered panorama (any multiple of its input size; the
/// simulator's 512×256 works for 128×64 and 64×32 models).
RoomClassification classify_panorama(const models::RoomClassifier& model, const sim::RenderOutput& pano);

/// @brief The same for several panoramas at once (one batched forward pass).
std::vector<RoomClassification> classify_panoramas(const models::RoomClassifier& model,
                                                   const std::vector<const sim::RenderOutput*>& panos);

/// @brief Probabilities over the model's classes [C] spread onto all region codes.
ClassDistribution to_region_distribution(const models::RoomClassifier& model, const float* probs);
/// @brief The same for any class list (one region code per output).
ClassDistribution to_region_distribution(const std::string& classes, const float* probs);

}  // namespace toponav::engine
