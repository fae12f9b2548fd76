#include "models/same_room.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "models/error.h"
#include "models/losses.h"
#include "models/ops.h"
#include "models/optim.h"
#include "models/weights_io.h"

namespace toponav::models {
namespace {

/// Layout of the "meta" tensor below. Version 1 (no appearance) files still load.
constexpr float kMetaVersion = 2.0f;

std::vector<int> layer_sizes(const SameRoomConfig& c) {
  std::vector<int> s = {2 * c.feature_dim + pose_dim(c.pose) + c.appearance_dim};
  s.insert(s.end(), c.hidden.begin(), c.hidden.end());
  s.push_back(1);
  return s;
}

/// [version, feature_dim, pose variant, L, appearance_dim, hidden count, hidden...]: the
/// architecture, so a weight file says what it is (version 1 had no appearance_dim).
Tensor meta_tensor(const SameRoomConfig& c) {
  std::vector<float> m = {kMetaVersion, static_cast<float>(c.feature_dim), static_cast<float>(c.pose),
                          static_cast<float>(kFourierLength), static_cast<float>(c.appearance_dim),
                          static_cast<float>(c.hidden.size())};
  for (int h : c.hidden) m.push_back(static_cast<float>(h));
  const int n = static_cast<int>(m.size());
  return Tensor::from({n}, std::move(m));
}

}  // namespace

std::string pose_input_name(PoseInput p) {
  switch (p) {
    case PoseInput::kNone: return "none";
    case PoseInput::kRaw: return "raw";
    case PoseInput::kFourier: return "fourier";
  }
  return "?";
}

std::optional<PoseInput> parse_pose_input(const std::string& s) {
  for (PoseInput p : {PoseInput::kNone, PoseInput::kRaw, PoseInput::kFourier})
    if (pose_input_name(p) == s) return p;
  return std::nullopt;
}

std::array<float, kRelativePoseDim> relative_pose(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  const float dx = std::fabs(b[0] - a[0]), dy = std::fabs(b[1] - a[1]), dz = std::fabs(b[2] - a[2]);
  const float dxy = std::sqrt(dx * dx + dy * dy);
  std::array<float, kRelativePoseDim> u = {dx, dy, dz, dxy};
  for (float& v : u) v = std::clamp(v / kPoseScale, 0.0f, kPoseClamp);
  return u;
}

std::vector<float> fourier_encode(const std::vector<float>& values, int length) {
  std::vector<float> out;
  out.reserve(values.size() * static_cast<size_t>(1 + 2 * length));
  for (float v : values) {
    out.push_back(v);
    for (int k = 0; k < length; ++k) {
      const double w = std::ldexp(M_PI, k) * v;  // 2^k π v
      out.push_back(static_cast<float>(std::sin(w)));
      out.push_back(static_cast<float>(std::cos(w)));
    }
  }
  return out;
}

int pose_dim(PoseInput p) {
  switch (p) {
    case PoseInput::kNone: return 0;
    case PoseInput::kRaw: return kRelativePoseDim;
    case PoseInput::kFourier: return kRelativePoseDim * (1 + 2 * kFourierLength);
  }
  return 0;
}

SameRoomNet::SameRoomNet(SameRoomConfig config, Rng& rng)
    : config_(std::move(config)),
      mlp_(layer_sizes(config_), rng),
      mean_(constant(Tensor({config_.feature_dim}, 0.0f))),
      inv_std_(constant(Tensor({config_.feature_dim}, 1.0f))),
      meta_(constant(meta_tensor(config_))) {}

int SameRoomNet::input_dim() const { return 2 * config_.feature_dim + pose_dim(config_.pose) + config_.appearance_dim; }

CameraInput PairSet::camera(int i) const {
  const size_t d = static_cast<size_t>(features.dim(1)), k = static_cast<size_t>(i);
  const bool colours = appearance.rank() == 2 && appearance.dim(1) > 0;
  return {features.data.data() + k * d, positions[k],
          colours ? appearance.data.data() + k * static_cast<size_t>(appearance.dim(1)) : nullptr};
}

void SameRoomNet::input_row(const CameraInput& a, const CameraInput& b, float* row) const {
  const int d = config_.feature_dim;
  const std::vector<float>& mu = mean_->value.data;
  const std::vector<float>& is = inv_std_->value.data;
  for (int i = 0; i < d; ++i) {
    row[i] = (a.feature[i] - mu[i]) * is[i];
    row[d + i] = (b.feature[i] - mu[i]) * is[i];
  }
  const int pd = pose_dim(config_.pose);
  if (config_.pose != PoseInput::kNone) {
    const auto u = relative_pose(a.position, b.position);
    const std::vector<float> p =
        config_.pose == PoseInput::kRaw ? std::vector<float>(u.begin(), u.end())
                                        : fourier_encode(std::vector<float>(u.begin(), u.end()), kFourierLength);
    std::copy(p.begin(), p.end(), row + 2 * d);
  }
  if (config_.appearance_dim == 0) return;
  if (!a.appearance || !b.appearance)
    throw Error("same-room classifier", "this net compares the cameras' colours; a camera has none");
  for (int i = 0; i < config_.appearance_dim; ++i)
    row[2 * d + pd + i] = kAppearanceScale * std::fabs(a.appearance[i] - b.appearance[i]);
}

std::vector<double> SameRoomNet::scores(const CameraInput& a, const std::vector<CameraInput>& others) const {
  if (others.empty()) return {};
  const int n = static_cast<int>(others.size()), w = input_dim();
  Tensor x({2 * n, w});
  for (int i = 0; i < n; ++i) {
    input_row(a, others[static_cast<size_t>(i)], x.data.data() + static_cast<size_t>(2 * i) * w);
    input_row(others[static_cast<size_t>(i)], a, x.data.data() + static_cast<size_t>(2 * i + 1) * w);
  }
  const Tensor logit = logits(constant(std::move(x)))->value;
  std::vector<double> s(static_cast<size_t>(n));
  auto sig = [](float z) { return 1.0 / (1.0 + std::exp(-static_cast<double>(z))); };
  for (int i = 0; i < n; ++i) s[static_cast<size_t>(i)] = 0.5 * (sig(logit[2 * i]) + sig(logit[2 * i + 1]));
  return s;
}

double SameRoomNet::score(const CameraInput& a, const CameraInput& b) const { return scores(a, {b})[0]; }

void SameRoomNet::set_normalisation(const Tensor& features) {
  if (features.rank() != 2 || features.dim(1) != config_.feature_dim)
    throw Error("same-room classifier", "normalisation rows of the wrong width");
  column_standardisation(features, mean_->value.data, inv_std_->value.data);
}

NamedParams SameRoomNet::all_params() const {
  NamedParams p = {{"meta", meta_}, {"norm.mean", mean_}, {"norm.inv_std", inv_std_}};
  append(p, "mlp.", mlp_.params());
  return p;
}

void SameRoomNet::save(const std::filesystem::path& path) const {
  NamedParams p = all_params();
  if (feature_source_) p.emplace_back("features_of", constant(checksum_tensor(*feature_source_)));
  save_weights(path, p);
}

void check_feature_source(const SameRoomNet& net, const std::filesystem::path& same_room_file,
                          const std::filesystem::path& classifier_file) {
  check_feature_source(net.feature_source(), same_room_file, classifier_file);
}

SameRoomNet SameRoomNet::load(const std::filesystem::path& path) {
  const NamedTensors file = read_weights(path);
  const Tensor* meta = nullptr;
  for (const auto& [name, t] : file)
    if (name == "meta") meta = &t;
  if (!meta) throw Error(path.string(), "missing tensor 'meta' (not a same-room classifier)");
  const std::vector<float>& m = meta->data;
  const auto small_whole = [](float v, float lo, float hi) { return std::isfinite(v) && v >= lo && v <= hi && v == std::floor(v); };
  // Every number is checked before any cast: a file holding 1e30 is refused, not undefined behaviour.
  const bool v1 = !m.empty() && m[0] == 1.0f, v2 = !m.empty() && m[0] == kMetaVersion;
  const size_t head = v2 ? 6 : 5;  // entries before the hidden widths
  const bool ok = (v1 || v2) && m.size() >= head && small_whole(m[1], 1, 1 << 16) && small_whole(m[2], 0, 2) &&
                  m[3] == static_cast<float>(kFourierLength) && (!v2 || small_whole(m[4], 0, 64)) &&
                  small_whole(m[head - 1], 0, 16) && m.size() == head + static_cast<size_t>(m[head - 1]) &&
                  std::all_of(m.begin() + static_cast<long>(head), m.end(), [&](float h) { return small_whole(h, 1, 1 << 16); });
  if (!ok) throw Error(path.string(), "tensor 'meta' does not describe a same-room classifier this build reads");
  SameRoomConfig c;
  c.feature_dim = static_cast<int>(m[1]);
  c.pose = static_cast<PoseInput>(static_cast<int>(m[2]));
  c.appearance_dim = v2 ? static_cast<int>(m[4]) : 0;
  c.hidden.clear();
  for (size_t i = head; i < m.size(); ++i) c.hidden.push_back(static_cast<int>(m[i]));
  std::vector<double> widths;
  for (int s : layer_sizes(c)) widths.push_back(s);
  check_declared_values(file, mlp_parameter_count(widths) + 2.0 * c.feature_dim, path);  // + the standardisation
  const Tensor* source = nullptr;
  for (const auto& [name, t] : file)
    if (name == "features_of") source = &t;
  Rng rng(0);
  SameRoomNet net(c, rng);
  NamedParams p = net.all_params();
  if (v1) p.front().second = constant(Tensor(meta->shape));  // read, not kept: the net describes itself as version 2
  Var source_var = constant(Tensor({2}));
  if (source) p.emplace_back("features_of", source_var);
  load_weights(path, p);
  if (source) net.set_feature_source(checksum_from_tensor(source_var->value, path));
  return net;
}

SameRoomNet train_same_room(const PairSet& data, SameRoomConfig config, const SameRoomTraining& opt,
                            std::vector<float>* loss_curve, const std::function<void(int, float)>& progress) {
  if (data.features.rank() != 2 || data.features.dim(1) != config.feature_dim)
    throw Error("same-room training", "features are " + shape_string(data.features.shape) + ", expected [V, " +
                                          std::to_string(config.feature_dim) + "]");
  if (data.pairs.empty()) throw Error("same-room training", "no pairs");
  const int have = data.appearance.rank() == 2 ? data.appearance.dim(1) : 0;
  if (config.appearance_dim != 0 && config.appearance_dim != have)
    throw Error("same-room training", "the net reads " + std::to_string(config.appearance_dim) +
                                          " colour numbers per camera, the set has " + std::to_string(have));
  Rng rng(opt.seed);
  SameRoomNet net(std::move(config), rng);
  net.set_normalisation(data.features);
  Adam adam(values_of(net.trainable()), {.lr = opt.lr, .weight_decay = opt.weight_decay});
  const int w = net.input_dim();
  std::vector<size_t> order(data.pairs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  auto camera = [&](int i) { return data.camera(i); };
  for (int epoch = 0; epoch < opt.epochs; ++epoch) {
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng.index(static_cast<int>(i)))]);
    double total = 0.0;
    for (size_t start = 0; start < order.size(); start += static_cast<size_t>(opt.batch)) {
      const size_t n = std::min(order.size() - start, static_cast<size_t>(opt.batch));
      Tensor x({static_cast<int>(n), w});
      std::vector<float> y(n);
      for (size_t k = 0; k < n; ++k) {
        const LabelledPair& p = data.pairs[order[start + k]];
        const bool swap = rng.uniform() < 0.5;
        net.input_row(camera(swap ? p.b : p.a), camera(swap ? p.a : p.b), x.data.data() + k * static_cast<size_t>(w));
        y[k] = p.same;
      }
      adam.zero_grad();
      const Var loss = binary_cross_entropy(net.logits(constant(std::move(x))), y);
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

double pair_accuracy(const SameRoomNet& net, const PairSet& data) {
  if (data.pairs.empty()) return 0.0;
  int right = 0;
  for (const LabelledPair& p : data.pairs) {
    right += (net.score(data.camera(p.a), data.camera(p.b)) > 0.5) == (p.same > 0.5f);
  }
  return static_cast<double>(right) / static_cast<double>(data.pairs.size());
}

}  // namespace toponav::models
