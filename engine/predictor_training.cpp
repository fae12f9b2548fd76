#include "engine/predictor_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"

#include "models/optim.h"

namespace toponav::engine {

float predictor_loss(const models::Cggn& net, const std::vector<PredictorSample>& samples, int batch) {
  batch = std::max(1, batch);
  double sum = 0.0;
  int n = 0;
  for (size_t start = 0; start < samples.size(); start += static_cast<size_t>(batch)) {
    std::vector<const models::CggnGraph*> g;
    std::vector<const models::CggnTarget*> t;
    for (size_t i = start; i < samples.size() && i < start + static_cast<size_t>(batch); ++i)
      g.push_back(&samples[i].input), t.push_back(&samples[i].target);
    const auto out = net.forward(g);
    sum += static_cast<double>(net.loss(out, g, t)->value[0]) * static_cast<double>(g.size());
    n += static_cast<int>(g.size());
  }
  return n ? static_cast<float>(sum / n) : 0.0f;
}

namespace {
void check_options(const PredictorTraining& opt) {
  if (opt.iterations < 1 || opt.batch < 1 || opt.val_every < 1)
    throw toponav::Error("train predictor", "iterations, batch and validation interval must be at least 1");
  if (!(opt.lr > 0 && opt.lr_final > 0 && opt.lr_final <= 1 && opt.weight_decay >= 0 && opt.weight_decay < 1))
    throw toponav::Error("train predictor", "the step size must be > 0, its final share in (0, 1] and the weight decay in [0, 1)");
}
}  // namespace

models::Cggn train_predictor(const std::vector<PredictorGraph>& train, const std::vector<PredictorGraph>& val,
                             const models::CggnConfig& config, const PredictorTraining& opt, PredictorTrainLog* log,
                             const std::function<void(int, const PredictorTrainLog&)>& progress) {
  check_options(opt);
  models::Rng init_rng(opt.seed);
  return train_predictor(train, val, models::Cggn(config, init_rng), opt, log, progress);
}

models::Cggn train_predictor(const std::vector<PredictorGraph>& train, const std::vector<PredictorGraph>& val,
                             models::Cggn&& init, const PredictorTraining& opt, PredictorTrainLog* log,
                             const std::function<void(int, const PredictorTrainLog&)>& progress) {
  check_options(opt);
  models::Cggn net = std::move(init);  // its parameters are this training's from here on
  const models::CggnConfig& config = net.config();
  models::Adam adam(values_of(net.trainable()), {.lr = opt.lr, .weight_decay = opt.weight_decay});
  models::Rng rng(opt.seed ^ 0x5851f42d4c957f2dull);
  SampleOptions so = opt.samples;
  so.new_nodes = config.new_nodes, so.max_nodes = config.max_nodes, so.classes = config.classes;
  std::vector<PredictorSample> val_set;
  if (!val.empty()) {
    models::Rng vr(opt.seed ^ 0x9e3779b97f4a7c15ull);
    SampleOptions vo = so;
    vo.soft_share = 0.0;  // the paper's observations: one-hot
    for (int i = 0; i < opt.val_samples; ++i) val_set.push_back(draw_sample(val, vr, vo));
  }
  PredictorTrainLog local;
  PredictorTrainLog& L = log ? *log : local;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<PredictorSample> batch(static_cast<size_t>(opt.batch));
  for (int it = 1; it <= opt.iterations; ++it) {
    std::vector<const models::CggnGraph*> g;
    std::vector<const models::CggnTarget*> t;
    for (auto& s : batch) {
      s = draw_sample(train, rng, so);
      g.push_back(&s.input), t.push_back(&s.target);
    }
    adam.zero_grad();
    float node = 0, edge = 0;
    const models::Var loss = net.loss(net.forward(g), g, t, &node, &edge);
    backward(loss);
    if (opt.lr_final == 1.0f) {
      adam.step();  // constant: the paper's
    } else {
      const double phase = static_cast<double>(it - 1) / std::max(1, opt.iterations - 1);  // 0 .. 1
      const double share = opt.lr_final + (1.0 - opt.lr_final) * 0.5 * (1.0 + std::cos(3.14159265358979323846 * phase));
      adam.step(static_cast<float>(opt.lr * share));
    }
    L.batch_loss.push_back(loss->value[0]);
    L.node_loss.push_back(node);
    L.edge_loss.push_back(edge);
    if (it % opt.val_every == 0 || it == opt.iterations) {
      if (!val_set.empty()) L.val_loss.push_back(predictor_loss(net, val_set, opt.batch));
      L.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      L.samples_per_second = L.seconds > 0 ? static_cast<double>(it) * opt.batch / L.seconds : 0.0;
      if (progress) progress(it, L);
    }
  }
  adam.zero_grad();
  return net;
}

}  // namespace toponav::engine
