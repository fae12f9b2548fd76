#include "models/room_classifier.h"

#include <cmath>

#include "models/error.h"
#include "models/ops.h"
#include "models/weights_io.h"

namespace toponav::models {
namespace {

void check_config(const RoomClassifierConfig& c) {
  if (c.width < 4 || c.height < 2) throw Error("room classifier", "input size must be at least 4x2");
  if (c.channels.empty()) throw Error("room classifier", "no conv stages");
  for (int ch : c.channels)
    if (ch < 1) throw Error("room classifier", "channel widths must be positive");
  if (c.stem_stride < 1 || c.stem_stride > 4) throw Error("room classifier", "stem stride must be 1..4");
  const int pools = static_cast<int>(c.channels.size()) - 1;
  if ((c.width / c.stem_stride >> pools) < 1 || (c.height / c.stem_stride >> pools) < 1)
    throw Error("room classifier", "input " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                                       " too small for " + std::to_string(pools) + " pooling stages");
  if (c.classes.size() < 2) throw Error("room classifier", "fewer than two classes");
  if (c.render_width < c.width || c.render_height < c.height || c.render_width % c.width || c.render_height % c.height)
    throw Error("room classifier", "render size " + std::to_string(c.render_width) + "x" + std::to_string(c.render_height) +
                                       " is not a multiple of the input size " + std::to_string(c.width) + "x" +
                                       std::to_string(c.height));
}

/// The config as tensors, so a weight file is self-describing. `render_size`: false only to read
/// files written before 'config.render_size' existed.
NamedParams config_tensors(const RoomClassifierConfig& c, bool render_size = true) {
  std::vector<float> ch(c.channels.begin(), c.channels.end());
  std::vector<float> cls;
  for (char code : c.classes) cls.push_back(static_cast<float>(static_cast<unsigned char>(code)));
  NamedParams p{{"config.input_size", constant(Tensor::from({2}, {float(c.width), float(c.height)}))},
                {"config.stem_stride", constant(Tensor::from({1}, {float(c.stem_stride)}))},
                {"config.channels", constant(Tensor::from({int(ch.size())}, ch))},
                {"config.classes", constant(Tensor::from({int(cls.size())}, cls))}};
  if (render_size)
    p.emplace_back("config.render_size", constant(Tensor::from({2}, {float(c.render_width), float(c.render_height)})));
  return p;
}

int as_int(float v, const std::string& where, const std::string& what) {
  if (!(v >= 0.0f && v < 1e6f) || std::floor(v) != v) throw Error(where, "bad value in '" + what + "'");
  return static_cast<int>(v);
}

}  // namespace

RoomClassifier::RoomClassifier(RoomClassifierConfig config, uint64_t seed)
    : config_((check_config(config), std::move(config))),
      head_([&] {
        Rng rng(seed);
        // Conv layers draw first, in stage order; the head draws from a separate stream so a
        // change of head size leaves the conv initialisation alone.
        int in = 3;
        for (int ch : config_.channels) {
          convs_.emplace_back(in, ch, Window{3, convs_.empty() ? config_.stem_stride : 1, 1}, rng);
          norms_.emplace_back(ch);
          in = ch;
        }
        Rng head_rng(seed ^ 0x9e3779b97f4a7c15ull);
        return Linear(config_.feature_dim(), config_.num_classes(), head_rng, Init::kXavier);
      }()) {}

RoomClassifier RoomClassifier::load(const std::filesystem::path& file) {
  const std::string where = file.string();
  const NamedTensors tensors = read_weights(file);
  RoomClassifierConfig c;
  c.channels.clear();
  c.classes.clear();
  bool size = false, channels = false, classes = false, stride = false, render = false;
  for (const auto& [name, t] : tensors) {
    if (name == "config.input_size" && t.size() == 2) {
      c.width = as_int(t[0], where, name), c.height = as_int(t[1], where, name), size = true;
    } else if (name == "config.render_size" && t.size() == 2) {
      c.render_width = as_int(t[0], where, name), c.render_height = as_int(t[1], where, name), render = true;
    } else if (name == "config.stem_stride" && t.size() == 1) {
      c.stem_stride = as_int(t[0], where, name), stride = true;
    } else if (name == "config.channels") {
      for (float v : t.data) c.channels.push_back(as_int(v, where, name));
      channels = true;
    } else if (name == "config.classes") {
      for (float v : t.data) {
        const int code = as_int(v, where, name);
        if (code < 33 || code > 126) throw Error(where, "bad region code in 'config.classes'");
        c.classes.push_back(static_cast<char>(code));
      }
      classes = true;
    }
  }
  if (!size || !channels || !classes || !stride)
    throw Error(where, "not a room classifier (no config.input_size / stem_stride / channels / classes)");
  try {
    check_config(c);
  } catch (const Error& e) {
    throw Error(where, e.what());
  }
  double declared = static_cast<double>(c.feature_dim()) * c.num_classes();  // at least the conv kernels and the head
  for (size_t i = 0; i < c.channels.size(); ++i) declared += 9.0 * (i ? c.channels[i - 1] : 3) * c.channels[i];
  check_declared_values(tensors, declared, file);
  RoomClassifier m(c, 0);
  NamedParams all = m.params();
  append(all, "", config_tensors(c, render));
  load_weights(file, all);
  return m;
}

void RoomClassifier::save(const std::filesystem::path& file) const {
  NamedParams all = params();
  append(all, "", config_tensors(config_));
  save_weights(file, all);
}

NamedParams RoomClassifier::params() const {
  NamedParams p;
  for (size_t i = 0; i < convs_.size(); ++i) {
    append(p, "conv" + std::to_string(i) + ".", convs_[i].params());
    append(p, "bn" + std::to_string(i) + ".", norms_[i].params());
  }
  append(p, "head.", head_.params());
  return p;
}

Var RoomClassifier::map_eval(const Var& x, Var* before_last) const {
  Var h = x;
  for (size_t i = 0; i < convs_.size(); ++i) {
    h = relu(norms_[i].eval(convs_[i](h)));
    if (before_last && i + 2 == convs_.size()) *before_last = h;
    if (i + 1 < convs_.size()) h = max_pool2d(h, 2, 2);
  }
  return h;
}

RoomClassifierOutput RoomClassifier::forward(const Tensor& images) const {
  if (images.rank() != 4 || images.dim(1) != 3 || images.dim(2) != config_.height || images.dim(3) != config_.width)
    throw Error("room classifier", "input has shape " + shape_string(images.shape) + ", expected [N, 3, " +
                                       std::to_string(config_.height) + ", " + std::to_string(config_.width) + "]");
  Var fine;
  const Var map = map_eval(constant(images), &fine);
  const Var f = global_avg_pool(map);
  const Var logits = head_(f);
  return {logits->value, f->value, map->value, fine ? fine->value : Tensor()};
}

RoomClassifier::Graph RoomClassifier::forward_train(const Var& images) {
  Var h = images;
  for (size_t i = 0; i < convs_.size(); ++i) {
    h = relu(norms_[i].train(convs_[i](h)));
    if (i + 1 < convs_.size()) h = max_pool2d(h, 2, 2);
  }
  const Var f = global_avg_pool(h);
  return {head_(f), f};
}

Tensor RoomClassifier::softmax(const Tensor& logits) {
  Tensor p = logits;
  const int n = p.dim(0), c = p.dim(1);
  for (int i = 0; i < n; ++i) {
    float* row = p.data.data() + static_cast<size_t>(i) * c;
    float mx = row[0];
    for (int j = 1; j < c; ++j) mx = std::max(mx, row[j]);
    double s = 0.0;
    for (int j = 0; j < c; ++j) s += (row[j] = std::exp(row[j] - mx));
    for (int j = 0; j < c; ++j) row[j] = static_cast<float>(row[j] / s);
  }
  return p;
}

}  // namespace toponav::models
