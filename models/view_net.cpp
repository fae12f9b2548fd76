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

Tensor ViewNet::probabilities(const Tensor& rows) const {
  const Var l = logits(rows);
  return softmax_rows(temperature_ ? scale(l, 1.0f / *temperature_) : l)->value;
}

void ViewNet::set_temperature(float t) {
  if (!std::isfinite(t) || t <= 0.0f || t >= 1e3f) throw Error("view model", "temperature must be in (0, 1000), got " + std::to_string(t));
  temperature_ = t;
}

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
  if (temperature_) p.emplace_back("calibration.temperature", constant(Tensor::from({1}, {*temperature_})));
  save_weights(path, p);
}

ViewNet ViewNet::load(const std::filesystem::path& path) {
  const NamedTensors file = read_weights(path);
  const Tensor* meta = nullptr;
  const Tensor* source = nullptr;
  const Tensor* temperature = nullptr;
  for (const auto& [name, t] : file) {
    if (name == "meta") meta = &t;
    if (name == "features_of") source = &t;
    if (name == "calibration.temperature") temperature = &t;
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
  std::vector<double> widths;
  for (int s : layer_sizes(c)) widths.push_back(s);
  check_declared_values(file, mlp_parameter_count(widths) + 2.0 * c.input_dim, path);  // + the standardisation
  Rng rng(0);
  ViewNet net(c, rng);
  NamedParams p = net.all_params();
  Var source_var = constant(Tensor({2}));
  if (source) p.emplace_back("features_of", source_var);
  Var temperature_var = constant(Tensor({1}));
  if (temperature) p.emplace_back("calibration.temperature", temperature_var);
  load_weights(path, p);
  if (source) net.set_feature_source(checksum_from_tensor(source_var->value, path));
  if (temperature) {
    try {
      net.set_temperature(temperature_var->value[0]);
    } catch (const Error& e) {
      throw Error(path.string(), e.what());
    }
  }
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
  const bool soft = !data.targets.data.empty();
  if (soft && (data.targets.rank() != 2 || data.targets.dim(0) != data.size() || data.targets.dim(1) != config.num_classes()))
    throw Error("view training", "targets are " + shape_string(data.targets.shape) + ", expected [" + std::to_string(data.size()) +
                                     ", " + std::to_string(config.num_classes()) + "]");
  Rng rng(opt.seed);
  ViewNet net(std::move(config), rng);
  net.set_normalisation(data.rows);
  Adam adam(values_of(net.trainable()), {.lr = opt.lr, .weight_decay = opt.weight_decay});
  const int d = net.config().input_dim, nc = net.config().num_classes();
  std::vector<size_t> order(static_cast<size_t>(data.size()));
  std::iota(order.begin(), order.end(), size_t{0});
  for (int epoch = 0; epoch < opt.epochs; ++epoch) {
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng.index(static_cast<int>(i)))]);
    double total = 0.0;
    for (size_t start = 0; start < order.size(); start += static_cast<size_t>(opt.batch)) {
      const size_t n = std::min(order.size() - start, static_cast<size_t>(opt.batch));
      Tensor x({static_cast<int>(n), d}), t(soft ? Shape{static_cast<int>(n), nc} : Shape{0});
      std::vector<int> y(n);
      for (size_t k = 0; k < n; ++k) {
        const size_t r = order[start + k];
        std::copy_n(data.rows.data.begin() + static_cast<long>(r * d), d, x.data.begin() + static_cast<long>(k * d));
        if (soft) std::copy_n(data.targets.data.begin() + static_cast<long>(r * nc), nc, t.data.begin() + static_cast<long>(k * nc));
        y[k] = data.labels[r];
      }
      adam.zero_grad();
      const Var loss = soft ? soft_cross_entropy(net.logits(x), t) : cross_entropy(net.logits(x), y);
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

namespace {

/// Mean NLL of the labels under softmax(L / t), L the logits [N, C].
double nll_at(const Tensor& L, const std::vector<int>& labels, double t) {
  const int n = L.dim(0), c = L.dim(1);
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    const float* row = L.data.data() + static_cast<size_t>(i) * c;
    double mx = -1e300;
    for (int k = 0; k < c; ++k) mx = std::max(mx, static_cast<double>(row[k]) / t);
    double z = 0.0;
    for (int k = 0; k < c; ++k) z += std::exp(static_cast<double>(row[k]) / t - mx);
    total += mx + std::log(z) - static_cast<double>(row[labels[static_cast<size_t>(i)]]) / t;
  }
  return total / n;
}

}  // namespace

float fit_temperature(const ViewNet& net, const ViewSet& held_out) {
  if (held_out.size() == 0) throw Error("view model", "no held-out views to fit the temperature on");
  const Tensor L = net.logits(held_out.rows)->value;
  // golden-section search on log T (NLL is convex in 1/T)
  double a = std::log(0.05), b = std::log(50.0);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = nll_at(L, held_out.labels, std::exp(c)), fd = nll_at(L, held_out.labels, std::exp(d));
  for (int it = 0; it < 60; ++it) {
    if (fc < fd) b = d, d = c, fd = fc, c = b - g * (b - a), fc = nll_at(L, held_out.labels, std::exp(c));
    else a = c, c = d, fc = fd, d = a + g * (b - a), fd = nll_at(L, held_out.labels, std::exp(d));
  }
  return static_cast<float>(std::exp((a + b) / 2.0));
}

double view_nll(const ViewNet& net, const ViewSet& data) {
  if (data.size() == 0) return 0.0;
  const Tensor L = net.logits(data.rows)->value;
  return nll_at(L, data.labels, net.temperature());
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
