#pragma once
/// @file
/// @brief Training the graph predictor (CGGN) on room-graph samples, and the paper's evaluation
/// of it next to the type-Markov stand-in on the same samples.
#include <functional>
#include <vector>

#include "engine/predictor_data.h"
#include "models/cggn.h"

namespace toponav::engine {

struct PredictorTraining {
  int iterations = 5000;
  int batch = 60;           //!< the paper's
  float lr = 1e-3f;         //!< the paper's (Adam)
  /// Step size at the last iteration as a share of `lr`, reached by a cosine; 1 keeps it
  /// constant (the paper's).
  float lr_final = 1.0f;
  float weight_decay = 0.0f;  //!< decoupled (AdamW); 0 = plain Adam, the paper's
  uint64_t seed = 0;        //!< initialisation and every sample drawn
  SampleOptions samples;
  int val_every = 100;      //!< iterations between validation losses
  int val_samples = 600;    //!< fixed validation samples (drawn once from the validation graphs)
};

struct PredictorTrainLog {
  std::vector<float> batch_loss, node_loss, edge_loss;
  std::vector<float> val_loss;  //!< after every val_every iterations (empty without validation graphs)
  double seconds = 0.0;
  double samples_per_second = 0.0;
};

/// @brief Adam on node cross-entropy + mixture-of-Bernoulli NLL, one fresh batch of samples per
/// iteration. Deterministic for a seed, whatever the thread count. `progress(iteration, log)`
/// after every val_every iterations.
models::Cggn train_predictor(const std::vector<PredictorGraph>& train, const std::vector<PredictorGraph>& val,
                             const models::CggnConfig& config, const PredictorTraining& opt, PredictorTrainLog* log,
                             const std::function<void(int, const PredictorTrainLog&)>& progress = {});

/// @brief The same training, started from `init` (e.g. weights trained on other buildings: a
/// fine-tuning) instead of a random net of `init`'s config; a fresh Adam, the samples drawn as
/// above from `opt.seed`. `init` is moved from (a copied Cggn would share its parameters).
models::Cggn train_predictor(const std::vector<PredictorGraph>& train, const std::vector<PredictorGraph>& val,
                             models::Cggn&& init, const PredictorTraining& opt, PredictorTrainLog* log,
                             const std::function<void(int, const PredictorTrainLog&)>& progress = {});

/// @brief Mean loss of `net` over samples (the tape of each batch is dropped at once).
float predictor_loss(const models::Cggn& net, const std::vector<PredictorSample>& samples, int batch = 60);

}  // namespace toponav::engine
