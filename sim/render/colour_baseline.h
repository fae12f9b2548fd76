#pragma once
/// @file
/// @brief The nearest-mean-colour room classifier: how much the room type shows in a
/// panorama's average colour alone. The appearance must keep it weak (issue: ≤ 40 %
/// class-averaged top-1), or a perception model could learn paint instead of furniture.
#include <Eigen/Core>
#include <map>
#include <vector>

#include "sim/building.h"
#include "sim/render/panorama_renderer.h"

namespace toponav::sim {

/// @brief One labelled panorama reduced to its mean colour.
struct ColourSample {
  char code = 0;                                    //!< region code of its viewpoint
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();   //!< mean sRGB, 0..1
};

/// @brief How the panoramas are rendered for the measurement.
struct ColourSampleConfig {
  int width = 128;        //!< px; the mean hardly changes with resolution
  int height = 64;        //!< px
  RenderConfig render;    //!< the renderer as the simulator uses it
};

/// @brief Mean colour of the panorama at every included, labelled viewpoint of `b` (heading 0).
/// @throws Error if `b` has no mesh
std::vector<ColourSample> colour_samples(const Building& b, const ColourSampleConfig& config = {});

/// @brief Per-class figures of the baseline.
struct ColourClassScore {
  int train = 0, test = 0, correct = 0;
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();  //!< class mean over the train samples
};

/// @brief Result of the baseline, rates in percent.
struct ColourBaselineResult {
  double class_avg_top1 = 0.0;  //!< mean over the classes present in test of per-class recall
  double top1 = 0.0;            //!< over all test samples
  int train_samples = 0, test_samples = 0;
  std::map<char, ColourClassScore> per_class;
};

/// @brief Fits one mean colour per class on `train` and labels each `test` sample with the
/// class of the nearest mean (Euclidean in sRGB). Test classes unseen in train count as misses.
ColourBaselineResult colour_baseline(const std::vector<ColourSample>& train, const std::vector<ColourSample>& test);

}  // namespace toponav::sim
