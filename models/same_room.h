#pragma once
/// @file
/// @brief The same-room (localisation) classifier of the paper's Mapping stage: an MLP, FC1–FC4
/// with ReLU, on both cameras' image features and their relative pose, giving the probability
/// that two panoramas were taken in the same room.
///
/// Pose = the relative position of the two cameras, not their absolute poses: building
/// coordinates are arbitrary (a network would learn a building's origin, not rooms), panoramas
/// are 360° so the cameras' headings carry nothing, and the question "same room?" depends on how
/// far apart the cameras are along each axis compared with typical room sizes. Rooms are
/// axis-aligned boxes in our buildings (and mostly in MP3D) but buildings have no canonical
/// orientation, so the signs are dropped: u = (|Δx|, |Δy|, |Δz|, ‖Δxy‖) / 10 m, clamped to [0, 2]
/// (anything farther than 20 m looks the same; a clamp keeps the periodic encoding from aliasing
/// far pairs onto near ones). It is symmetric in the two cameras; the features are made symmetric
/// by scoring both orders and averaging.
///
/// Variants (the paper's localisation study): no pose; raw u (4 numbers); u Fourier-encoded with
/// L = 5: per component [u, sin(2^k π u), cos(2^k π u)] for k = 0..L−1 (44 numbers).
///
/// Appearance (optional, `SameRoomConfig::appearance_dim`): each camera also carries a few colour
/// numbers of its panorama (engine::panorama_appearance: the median colour of the floor band and
/// of the wall band); the net reads kAppearanceScale · |a − b| per number. The room classifier's
/// features are trained to name the room *type*, so two rooms of one type that look different to
/// a person (two hallway regions of one corridor, one with a slate floor and green walls, the
/// next with white tiles) score as the same room without it (docs/perception.md, Mapping).
#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "models/autograd.h"
#include "models/init.h"
#include "models/layers.h"

namespace toponav::models {

enum class PoseInput { kNone = 0, kRaw = 1, kFourier = 2 };

/// "none" | "raw" | "fourier".
std::string pose_input_name(PoseInput p);
/// Inverse of pose_input_name; nullopt on anything else.
std::optional<PoseInput> parse_pose_input(const std::string& s);

constexpr int kFourierLength = 5;        //!< L of the paper's best variant
constexpr float kPoseScale = 10.0f;      //!< m per unit of u
constexpr float kPoseClamp = 2.0f;       //!< u is clamped to [0, kPoseClamp]
constexpr int kRelativePoseDim = 4;      //!< |Δx|, |Δy|, |Δz|, ‖Δxy‖
constexpr float kAppearanceScale = 10.0f;  //!< the appearance input is this × |a − b|

/// u of two camera positions (m): see the file comment.
std::array<float, kRelativePoseDim> relative_pose(const std::array<float, 3>& a, const std::array<float, 3>& b);
/// Per value v: [v, sin(2^0 π v), cos(2^0 π v), ..., sin(2^{L−1} π v), cos(2^{L−1} π v)].
std::vector<float> fourier_encode(const std::vector<float>& values, int length = kFourierLength);
/// Width of the pose part of the input.
int pose_dim(PoseInput p);

/// @brief Architecture of a same-room net (stored in its weight file).
struct SameRoomConfig {
  int feature_dim = 64;                   //!< per camera (the room classifier's penultimate width)
  PoseInput pose = PoseInput::kFourier;
  std::vector<int> hidden = {256, 128, 64};  //!< FC1–FC3 widths; FC4 gives the logit
  int appearance_dim = 0;                 //!< colour numbers per camera it reads (0: none)
};

/// @brief One camera as the net sees it.
struct CameraInput {
  const float* feature = nullptr;  //!< feature_dim values
  std::array<float, 3> position{};  //!< m
  const float* appearance = nullptr;  //!< SameRoomConfig::appearance_dim values (unused when 0)
};

/// @brief The MLP with its input standardisation (feature mean and std from the training set).
class SameRoomNet {
 public:
  SameRoomNet(SameRoomConfig config, Rng& rng);
  /// @brief Reads a weight file written by `save`.
  /// @throws models::Error "<path>: <what>" on a missing, corrupt or mismatched file
  static SameRoomNet load(const std::filesystem::path& path);
  void save(const std::filesystem::path& path) const;

  const SameRoomConfig& config() const { return config_; }
  int input_dim() const;
  /// Writes one input row for (a, b) in this order into `row` (input_dim() floats).
  /// @throws Error when the net reads appearance and a camera has none
  void input_row(const CameraInput& a, const CameraInput& b, float* row) const;
  /// Logits [N, 1] of input rows [N, input_dim()].
  Var logits(const Var& x) const { return mlp_(x); }
  /// Probability that a and b are in the same room: mean of both orders' sigmoids.
  double score(const CameraInput& a, const CameraInput& b) const;
  /// Scores of `a` against each of `others`, batched.
  std::vector<double> scores(const CameraInput& a, const std::vector<CameraInput>& others) const;

  /// The room classifier whose features this net was trained on: that weight file's checksum
  /// (models::weights_checksum), stored in the file as tensor "features_of"; empty for files
  /// written before it was recorded. Features of another classifier make the scores meaningless
  /// even at the same width.
  std::optional<uint32_t> feature_source() const { return feature_source_; }
  void set_feature_source(uint32_t checksum) { feature_source_ = checksum; }

  /// Sets the standardisation from training features [V, feature_dim].
  void set_normalisation(const Tensor& features);
  /// Trainable parameters (Adam's list); the standardisation is not among them.
  NamedParams trainable() const { return mlp_.params(); }
  /// Everything the weight file holds, in file order.
  NamedParams all_params() const;

 private:
  SameRoomConfig config_;
  MLP mlp_;
  Var mean_, inv_std_, meta_;  //!< [feature_dim], [feature_dim], architecture numbers
  std::optional<uint32_t> feature_source_;
};

/// @brief Throws models::Error ("<same_room_file>: ...", one line) when `net` records a feature
/// source and `classifier_file` is not it.
void check_feature_source(const SameRoomNet& net, const std::filesystem::path& same_room_file,
                          const std::filesystem::path& classifier_file);

/// @brief A labelled pair of rows of a feature table.
struct LabelledPair {
  int a = 0, b = 0;
  float same = 0.0f;  //!< 1 = same room
};

/// @brief A training set: per-camera features and positions, and pairs of them.
struct PairSet {
  Tensor features;                               //!< [V, feature_dim]
  std::vector<std::array<float, 3>> positions;   //!< V, m
  Tensor appearance;                             //!< [V, A] colour numbers per camera (A may be 0)
  std::vector<LabelledPair> pairs;
  /// Camera `i` as the net sees it (appearance when the set has it).
  CameraInput camera(int i) const;
};

struct SameRoomTraining {
  int epochs = 12;
  int batch = 100;      //!< pairs per step (the paper's batch size)
  float lr = 1e-3f;
  float weight_decay = 1e-4f;
  uint64_t seed = 0;    //!< initialisation, pair order and the order of the two cameras
};

/// @brief Trains a net with BCE on `data`; each pair is shown in a random order of its cameras.
/// `progress(epoch, mean_loss)` is called after every epoch. Deterministic given the seed.
SameRoomNet train_same_room(const PairSet& data, SameRoomConfig config, const SameRoomTraining& opt,
                            std::vector<float>* loss_curve = nullptr,
                            const std::function<void(int, float)>& progress = {});

/// Fraction of pairs whose score is on the right side of 0.5.
double pair_accuracy(const SameRoomNet& net, const PairSet& data);

}  // namespace toponav::models
