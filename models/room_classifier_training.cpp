#include "models/room_classifier_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "models/error.h"
#include "models/init.h"
#include "models/losses.h"
#include "models/optim.h"

namespace toponav::models {

void ImageSet::write(int i, Tensor& batch, int slot, int roll, bool flip) const {
  const int h = height, w = width;
  const float norm = 1.0f / (255.0f * static_cast<float>(box) * kInputScale);
  const float offset = kInputMean / kInputScale;
  const uint16_t* src = sums.data() + static_cast<size_t>(i) * image_values();
  float* out = batch.data.data() + static_cast<size_t>(slot) * image_values();
  roll = ((roll % w) + w) % w;
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < h; ++y) {
      const uint16_t* row = src + (static_cast<size_t>(c) * h + y) * w;
      float* orow = out + (static_cast<size_t>(c) * h + y) * w;
      for (int x = 0; x < w; ++x) {
        const int xs = flip ? w - 1 - x : x;
        orow[(x + roll) % w] = static_cast<float>(row[xs]) * norm - offset;
      }
    }
}

RoomTrainLog train_room_classifier(RoomClassifier& model, const ImageSet& data, const RoomTrainConfig& cfg,
                                   const RoomTrainProgress& progress) {
  const auto& mc = model.config();
  if (data.width != mc.width || data.height != mc.height)
    throw Error("train room classifier", "images are " + std::to_string(data.width) + "x" + std::to_string(data.height) +
                                             ", the model takes " + std::to_string(mc.width) + "x" + std::to_string(mc.height));
  if (data.size() < 2) throw Error("train room classifier", "fewer than two training images");
  if (cfg.epochs < 1 || cfg.batch < 2) throw Error("train room classifier", "epochs >= 1 and batch >= 2 required");
  const int C = model.num_classes();
  std::vector<int> count(static_cast<size_t>(C), 0);
  for (int l : data.labels) {
    if (l < 0 || l >= C) throw Error("train room classifier", "label outside the class list");
    ++count[static_cast<size_t>(l)];
  }
  std::vector<float> weights;
  if (cfg.class_weight_power > 0.0f) {
    int present = 0;
    for (int n : count) present += n > 0;
    const double mean = static_cast<double>(data.size()) / std::max(present, 1);
    for (int n : count) weights.push_back(n > 0 ? static_cast<float>(std::pow(mean / n, cfg.class_weight_power)) : 0.0f);
  }

  NamedParams named = model.params();
  Adam opt(values_of(named), {.weight_decay = cfg.weight_decay});  // its step size per step: the cosine below
  Rng rng(cfg.seed);
  RoomTrainLog log;
  std::vector<int> order(static_cast<size_t>(data.size()));
  std::iota(order.begin(), order.end(), 0);
  const int batches = data.size() / cfg.batch;  // the last partial batch is dropped (BatchNorm)
  const int total_steps = std::max(1, batches * cfg.epochs);
  const auto t0 = std::chrono::steady_clock::now();
  long images = 0;
  for (int epoch = 1; epoch <= cfg.epochs; ++epoch) {
    for (int i = data.size() - 1; i > 0; --i) std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(rng.index(i + 1))]);
    double loss_sum = 0.0;
    int correct = 0, seen = 0;
    for (int b = 0; b < batches; ++b) {
      const int step = (epoch - 1) * batches + b;
      const float lr = cfg.lr * (0.05f + 0.95f * 0.5f * (1.0f + std::cos(3.14159265f * step / total_steps)));
      Tensor x({cfg.batch, 3, mc.height, mc.width});
      std::vector<int> labels(static_cast<size_t>(cfg.batch));
      for (int s = 0; s < cfg.batch; ++s) {
        const int i = order[static_cast<size_t>(b * cfg.batch + s)];
        const int roll = cfg.roll ? rng.index(mc.width) : 0;
        const bool flip = cfg.flip && rng.index(2) == 1;
        data.write(i, x, s, roll, flip);
        labels[static_cast<size_t>(s)] = data.labels[static_cast<size_t>(i)];
      }
      opt.zero_grad();
      const auto g = model.forward_train(constant(std::move(x)));
      const Var loss = cfg.loss == RoomLoss::kFocal ? focal_loss(g.logits, labels, cfg.gamma, weights)
                                                    : cross_entropy(g.logits, labels, weights);
      backward(loss);
      opt.step(lr);
      log.batch_loss.push_back(loss->value[0]);
      loss_sum += loss->value[0];
      const Tensor& L = g.logits->value;
      for (int s = 0; s < cfg.batch; ++s) {
        const float* row = L.data.data() + static_cast<size_t>(s) * C;
        correct += (std::max_element(row, row + C) - row) == labels[static_cast<size_t>(s)];
      }
      seen += cfg.batch;
      images += cfg.batch;
    }
    log.epoch_loss.push_back(static_cast<float>(loss_sum / std::max(batches, 1)));
    log.epoch_acc.push_back(seen ? 100.0f * correct / seen : 0.0f);
    log.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log.images_per_second = log.seconds > 0 ? images / log.seconds : 0.0;
    if (progress) progress(epoch, log);
  }
  return log;
}

RoomScores score_room_classifier(const RoomClassifier& model, const ImageSet& data, int batch) {
  const int C = model.num_classes();
  RoomScores r;
  r.confusion.assign(static_cast<size_t>(C), std::vector<int>(static_cast<size_t>(C), 0));
  r.count.assign(static_cast<size_t>(C), 0);
  r.top1 = r.count;
  r.top5 = r.count;
  for (int start = 0; start < data.size(); start += batch) {
    const int n = std::min(batch, data.size() - start);
    Tensor x({n, 3, data.height, data.width});
    for (int s = 0; s < n; ++s) data.write(start + s, x, s);
    const Tensor logits = model.forward(x).logits;
    for (int s = 0; s < n; ++s) {
      const int label = data.labels[static_cast<size_t>(start + s)];
      if (label < 0 || label >= C) continue;
      const float* row = logits.data.data() + static_cast<size_t>(s) * C;
      std::vector<int> idx(static_cast<size_t>(C));
      std::iota(idx.begin(), idx.end(), 0);
      std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return row[a] > row[b]; });
      const auto L = static_cast<size_t>(label);
      ++r.count[L];
      ++r.confusion[L][static_cast<size_t>(idx[0])];
      r.top1[L] += idx[0] == label;
      r.top5[L] += std::find(idx.begin(), idx.begin() + std::min(5, C), label) != idx.begin() + std::min(5, C);
    }
  }
  return r;
}

namespace {
double class_avg(const std::vector<int>& hits, const std::vector<int>& count) {
  double s = 0.0;
  int k = 0;
  for (size_t c = 0; c < count.size(); ++c)
    if (count[c] > 0) s += static_cast<double>(hits[c]) / count[c], ++k;
  return k ? 100.0 * s / k : 0.0;
}
}  // namespace

double RoomScores::class_avg_top1() const { return class_avg(top1, count); }
double RoomScores::class_avg_top5() const { return class_avg(top5, count); }
double RoomScores::overall_top1() const {
  const int n = std::accumulate(count.begin(), count.end(), 0);
  return n ? 100.0 * std::accumulate(top1.begin(), top1.end(), 0) / n : 0.0;
}

}  // namespace toponav::models
