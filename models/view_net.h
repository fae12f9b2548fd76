#pragma once
/// @file
/// @brief The view model: an MLP that names the room type a candidate leads to from what the
/// agent sees towards it (engine/view_features.h makes the input rows from the room
/// classifier's feature map). Its softmax is the candidate feature u_i of the navigator and the
/// rules (the paper's Navigation section). Trained with cross-entropy on views labelled with the
/// room type of the candidate's viewpoint, or against soft targets (the types its view cone
/// shows; docs/perception.md, "Views towards candidates" and "Finer views").
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "models/autograd.h"
#include "models/init.h"
#include "models/layers.h"

namespace toponav::models {

/// @brief Architecture of a view model (stored in its weight file).
struct ViewNetConfig {
  int input_dim = 0;                   //!< width of a view row
  std::vector<int> hidden = {256, 128};
  std::string classes;                 //!< region codes, one per output, in order
  int num_classes() const { return static_cast<int>(classes.size()); }
};

/// @brief Labelled view rows.
struct ViewSet {
  Tensor rows;              //!< [N, input_dim]
  std::vector<int> labels;  //!< [N] index into the classes
  Tensor targets;           //!< [N, C] soft targets, rows summing to 1 (empty: train on the labels)
  int size() const { return static_cast<int>(labels.size()); }
};

class ViewNet {
 public:
  ViewNet(ViewNetConfig config, Rng& rng);
  /// @throws models::Error "<path>: <what>" on a missing, corrupt or mismatched file
  static ViewNet load(const std::filesystem::path& path);
  void save(const std::filesystem::path& path) const;

  const ViewNetConfig& config() const { return config_; }
  const std::string& classes() const { return config_.classes; }
  /// Logits [N, C] of raw rows [N, input_dim] (standardised inside).
  Var logits(const Tensor& rows) const;
  /// Softmax probabilities [N, C] of logits / temperature(). @throws Error on a wrong width or a
  /// non-finite value.
  Tensor probabilities(const Tensor& rows) const;
  /// Temperature scaling (calibration): probabilities are softmax(logits / T); 1 unless set
  /// (fit_temperature on held-out views, or `train view --temperature`). Stored as 'calibration.temperature' when set.
  float temperature() const { return temperature_.value_or(1.0f); }
  /// @throws Error unless 0 < t < 1e3 and finite
  void set_temperature(float t);

  /// The room classifier whose feature maps the rows came from (its weight file's checksum).
  std::optional<uint32_t> feature_source() const { return feature_source_; }
  void set_feature_source(uint32_t checksum) { feature_source_ = checksum; }
  /// Sets the standardisation from training rows.
  void set_normalisation(const Tensor& rows);
  NamedParams trainable() const { return mlp_.params(); }
  NamedParams all_params() const;

 private:
  ViewNetConfig config_;
  MLP mlp_;
  Var mean_, inv_std_, meta_;
  std::optional<uint32_t> feature_source_;
  std::optional<float> temperature_;
};

struct ViewTraining {
  int epochs = 30;
  int batch = 128;
  float lr = 1e-3f;
  float weight_decay = 1e-4f;
  uint64_t seed = 0;  //!< initialisation and row order
};

/// @brief Trains with cross-entropy against the labels, or against the soft targets when the set
/// has them (models::soft_cross_entropy); `progress(epoch, mean_loss)` after every epoch.
/// Deterministic given the seed. @throws Error on an empty set or mismatched shapes.
ViewNet train_view_net(const ViewSet& data, ViewNetConfig config, const ViewTraining& opt,
                       std::vector<float>* loss_curve = nullptr, const std::function<void(int, float)>& progress = {});

/// The temperature T minimising the mean negative log-likelihood of `held_out`'s labels under
/// softmax(logits / T) (golden-section search on log T over [0.05, 50]); the top class of every
/// row is unchanged by it. @throws Error on an empty set.
float fit_temperature(const ViewNet& net, const ViewSet& held_out);
/// Mean negative log-likelihood of the labels under net.probabilities (nats).
double view_nll(const ViewNet& net, const ViewSet& data);

/// Share of rows whose top class is their label (0 for an empty set).
double view_top1(const ViewNet& net, const ViewSet& data);

}  // namespace toponav::models
