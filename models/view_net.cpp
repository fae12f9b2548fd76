#include "models/view_net.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "models/error.h"
#include "models/losses.h"
#include "models/ops.h"
#include "models/optim.h"
#include "models/weights_io.h"

namespace toponav::models {
namespace {

constexpr float kMetaVersion = 1.0f;

std::vector<int> layer_sizes(const ViewNetConfig& c) {
  std::vector<int> s = {c.input_dim};
  s.insert(s.end(), c.hidden.begin(), c.hidden.end());
  s.push_back(c.num_classes());
  return s;
}

/// [version, input_dim, class count, hidden count, hidden..., class codes...].
Tensor meta_tensor(const ViewNetConfig& c) {
  std::vector<float> m = {kMetaVersion, static_cast<float>(c.input_dim), static_cast<float>(c.classes.size()),
                          static_cast<float>(c.hidden.size())};
  for (int h : c.hidden) m.push_back(static_cast<float>(h));
  for (char k : c.classes) m.push_back(static_cast<float>(static_cast<unsigned char>(k)));
  const int n = static_cast<int>(m.size());
  return Tensor::from({n}, std::move(m));
}

void check_config(const ViewNetConfig& c, const std::string& where) {
  if (c.input_dim < 1 || c.num_classes() < 2) throw Error(where, "a view model needs an input width and at least 2 classes");
  for (int h : c.hidden)
    if (h < 1) throw Error(where, "hidden widths must be positive");
}

}  // namespace

ViewNet::ViewNet(ViewNetConfig config, Rng& rng)
    : config_((check_config(config, "view model"), std::move(config))),
      mlp_(layer_sizes(config_), rng),
      mean_(constant(Tensor({config_.input_dim}, 0.0f))),
      inv_std_(constant(Tensor({config_.input_dim}, 1.0f))),
      meta_(constant(meta_tensor(config_))) {}

Var ViewNet::logits(const Tensor& rows) const {
  if (rows.rank() != 2 || rows.dim(1) != config_.input_dim)
    throw Error("view model", "rows are " + shape_string(rows.shape) + ", expected [N, " + std::to_string(config_.input_dim) + "]");
  Tensor x = rows;
  const int n = x.dim(0), d = config_.input_dim;
  const std::vector<float>& mu = mean_->value.data;
  const std::vector<float>& is = inv_std_->value.data;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) {
      float& v = x.data[static_cast<size_t>(i) * d + j];
      if (!std::isfinite(v)) throw Error("view model", "input row " + std::to_string(i) + " holds a non-finite value");
      v = (v - mu[static_cast<size_t>(j)]) * is[static_cast<size_t>(j)];
    }
  return mlp_(constant(std::move(x)));
}

Tensor ViewNet::probabilities(const Tensor& rows) const { return softmax_rows(logits(rows))->value; }

void ViewNet::set_normalisation(const Tensor& rows) {
  if (rows.rank() != 2 || rows.dim(1) != config_.input_dim)
    throw Error("view model", "normalisation rows of the wrong width");
  column_standardisation(rows, mean_->value.data, inv_std_->value.data);
}

NamedParams ViewNet::all_params() const {
  NamedParams p = {{"meta", meta_}, {"norm.mean", mean_}, {"norm.inv_std", inv_std_}};
  append(p, "mlp.", mlp_.params());
  return p;
}

void ViewNet::save(const std::filesystem::path& path) const {
  NamedParams p = all_params();
  if (feature_source_) p.emplace_back("features_of", constant(checksum_tensor(*feature_source_)));
  save_weights(path, p);
}

ViewNet ViewNet::load(const std::filesystem::path& path) {
  const NamedTensors file = read_weights(path);
  const Tensor* meta = nullptr;
  const Tensor* source = nullptr;
  for (const auto& [name, t] : file) {
    if (name == "meta") meta = &t;
    if (name == "features_of") source = &t;
  }
  if (!meta) throw Error(path.string(), "missing tensor 'meta' (not a view model)");
  const std::vector<float>& m = meta->data;
  auto bad = [&] { return Error(path.string(), "tensor 'meta' does not describe a view model this build reads"); };
  for (float v : m)
    if (!std::isfinite(v)) throw bad();
  if (m.size() < 4 || m[0] != kMetaVersion || m[1] < 1 || m[2] < 2 || m[3] < 0 || m[1] > 1e6 || m[2] > 256 || m[3] > 16)
    throw bad();
  const size_t nh = static_cast<size_t>(m[3]), nc = static_cast<size_t>(m[2]);
  if (m.size() != 4 + nh + nc) throw bad();
  ViewNetConfig c;
  c.input_dim = static_cast<int>(m[1]);
  c.hidden.clear();
  for (size_t i = 0; i < nh; ++i) {
    if (m[4 + i] < 1 || m[4 + i] > 1e5) throw bad();
    c.hidden.push_back(static_cast<int>(m[4 + i]));
  }
  for (size_t i = 0; i < nc; ++i) {
    const float k = m[4 + nh + i];
    if (k < 33 || k > 126) throw bad();
    c.classes.push_back(static_cast<char>(k));
  }
  Rng rng(0);
  ViewNet net(c, rng);
  NamedParams p = net.all_params();
  Var source_var = constant(Tensor({2}));
  if (source) p.emplace_back("features_of", source_var);
  load_weights(path, p);
  if (source) net.set_feature_source(checksum_from_tensor(source_var->value, path));
  for (const auto& [name, var] : p)
    for (float v : var->value.data)
      if (!std::isfinite(v)) throw Error(path.string(), "tensor '" + name + "' holds a non-finite value");
  return net;
}

ViewNet train_view_net(const ViewSet& data, ViewNetConfig config, const ViewTraining& opt, std::vector<float>* loss_curve,
                       const std::function<void(int, float)>& progress) {
  if (data.size() == 0) throw Error("view training", "no labelled views");
  if (data.rows.rank() != 2 || data.rows.dim(0) != data.size() || data.rows.dim(1) != config.input_dim)
    throw Error("view training", "rows are " + shape_string(data.rows.shape) + " for " + std::to_string(data.size()) +
                                     " labels, expected width " + std::to_string(config.input_dim));
  for (int l : data.labels)
    if (l < 0 || l >= config.num_classes()) throw Error("view training", "label " + std::to_string(l) + " is not a class");
  Rng rng(opt.seed);
  ViewNet net(std::move(config), rng);
  net.set_normalisation(data.rows);
  Adam adam(values_of(net.trainable()), {.lr = opt.lr, .weight_decay = opt.weight_decay});
  const int d = net.config().input_dim;
  std::vector<size_t> order(static_cast<size_t>(data.size()));
  std::iota(order.begin(), order.end(), size_t{0});
  for (int epoch = 0; epoch < opt.epochs; ++epoch) {
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng.index(static_cast<int>(i)))]);
    double total = 0.0;
    for (size_t start = 0; start < order.size(); start += static_cast<size_t>(opt.batch)) {
      const size_t n = std::min(order.size() - start, static_cast<size_t>(opt.batch));
      Tensor x({static_cast<int>(n), d});
      std::vector<int> y(n);
      for (size_t k = 0; k < n; ++k) {
        const size_t r = order[start + k];
        std::copy_n(data.rows.data.begin() + static_cast<long>(r * d), d, x.data.begin() + static_cast<long>(k * d));
        y[k] = data.labels[r];
      }
      adam.zero_grad();
      const Var loss = cross_entropy(net.logits(x), y);
      backward(loss);
      adam.step();
      total += static_cast<double>(loss->value[0]) * static_cast<double>(n);
    }
    const float mean_loss = static_cast<float>(total / static_cast<double>(order.size()));
    if (loss_curve) loss_curve->push_back(mean_loss);
    if (progress) progress(epoch, mean_loss);
  }
  return net;
}

double view_top1(const ViewNet& net, const ViewSet& data) {
  if (data.size() == 0) return 0.0;
  const Tensor p = net.probabilities(data.rows);
  const int c = p.dim(1);
  int right = 0;
  for (int i = 0; i < data.size(); ++i) {
    const float* row = p.data.data() + static_cast<size_t>(i) * c;
    right += static_cast<int>(std::max_element(row, row + c) - row) == data.labels[static_cast<size_t>(i)];
  }
  return static_cast<double>(right) / data.size();
}

}  // namespace toponav::models
