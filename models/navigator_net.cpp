#include "models/navigator_net.h"

#include <cmath>
#include <string>

#include "models/error.h"
#include "models/losses.h"
#include "models/ops.h"
#include "models/weights_io.h"

namespace toponav::models {
namespace {

constexpr float kMetaVersion = 2.0f;  // 2 added `residual` (version 1 files: 10 entries, not residual)

Tensor meta_tensor(const NavigatorConfig& c) {
  return Tensor::from({11}, {kMetaVersion, static_cast<float>(c.classes), static_cast<float>(c.node_dim),
                             static_cast<float>(c.candidate_dim), static_cast<float>(c.current_dim),
                             static_cast<float>(c.previous_dim), static_cast<float>(c.hidden),
                             static_cast<float>(c.model_dim), static_cast<float>(c.heads), c.graph ? 1.0f : 0.0f,
                             c.residual ? 1.0f : 0.0f});
}

void check_config(const NavigatorConfig& c, const std::string& where) {
  if (c.classes < 2 || c.node_dim < 1 || c.candidate_dim < 1 || c.current_dim < 1 || c.previous_dim < 1 ||
      c.hidden < 1 || c.model_dim < 1 || c.heads < 1 || c.model_dim % c.heads != 0)
    throw Error(where, "not a navigator architecture (sizes must be positive, model_dim divisible by heads)");
}

void check_finite(const std::vector<float>& v, const char* what) {
  for (float x : v)
    if (!std::isfinite(x)) throw Error("navigator", std::string(what) + " holds a non-finite value");
}

Var row_of(const std::vector<float>& v) { return constant(Tensor::from({1, static_cast<int>(v.size())}, v)); }

}  // namespace

NavigatorNet::NavigatorNet(NavigatorConfig config, Rng& rng)
    : config_((check_config(config, "navigator"), config)),
      init_h_({config.classes, config.hidden, config.hidden, config.hidden}, rng),
      init_c_({config.classes, config.hidden, config.hidden, config.hidden}, rng),
      node_embed_(config.node_dim, config.model_dim, rng),
      encoder_(config.model_dim, config.heads, rng),
      encoder_norm_(config.model_dim),
      query_(config.hidden, config.model_dim, rng, Init::kXavier),
      lstm_(config.model_dim + config.current_dim + config.previous_dim, config.hidden, rng),
      w3_(config.hidden, config.model_dim, rng, Init::kXavier),
      w4_(config.candidate_dim, config.model_dim, rng),
      w5_(config.model_dim, 1, rng, Init::kXavier),
      prior_gain_(parameter(Tensor::from({1, 1}, {1.0f}))),
      meta_(constant(meta_tensor(config))) {
  if (config_.residual)
    for (const auto& [name, v] : w5_.params()) std::fill(v->value.data.begin(), v->value.data.end(), 0.0f);
}

LSTMState NavigatorNet::initial(int destination) const {
  if (destination < 0 || destination >= config_.classes)
    throw Error("navigator", "destination " + std::to_string(destination) + " is not a class");
  Tensor d({1, config_.classes});
  d[static_cast<size_t>(destination)] = 1.0f;
  const Var x = constant(std::move(d));
  return {init_h_(x), init_c_(x)};
}

Var NavigatorNet::step(const NavigatorStep& in, LSTMState& state) const {
  const NavigatorConfig& c = config_;
  const int C = in.candidates.rank() == 2 ? in.candidates.dim(0) : 0;
  if (C < 1 || in.candidates.dim(1) != c.candidate_dim)
    throw Error("navigator", "candidate rows are " + shape_string(in.candidates.shape) + ", expected [C >= 1, " +
                                 std::to_string(c.candidate_dim) + "]");
  if (static_cast<int>(in.current.size()) != c.current_dim || static_cast<int>(in.previous.size()) != c.previous_dim)
    throw Error("navigator", "current or previous row of the wrong width");
  check_finite(in.candidates.data, "a candidate row");
  check_finite(in.current, "the current row");
  check_finite(in.previous, "the previous-action row");
  Var g;
  const int N = in.nodes.rank() == 2 ? in.nodes.dim(0) : 0;
  if (c.graph && N > 0) {
    if (in.nodes.dim(1) != c.node_dim)
      throw Error("navigator", "node rows are " + shape_string(in.nodes.shape) + ", expected width " + std::to_string(c.node_dim));
    check_finite(in.nodes.data, "a node row");
    const Var e = relu(node_embed_(constant(in.nodes)));
    const Var s = encoder_norm_(add(e, encoder_(e, e)));
    g = scaled_dot_product_attention(query_(state.h), s, s);
  } else {
    g = constant(Tensor({1, c.model_dim}));
  }
  state = lstm_(concat_cols({g, row_of(in.current), row_of(in.previous)}), state);
  const Var hq = gather_rows(w3_(state.h), std::vector<int>(static_cast<size_t>(C), 0));  // [C, D]
  const Var u = relu(w4_(constant(in.candidates)));                                       // [C, D]
  const Var logits = reshape(w5_(mul(hq, u)), {1, C});
  if (!c.residual) return logits;
  if (static_cast<int>(in.prior.size()) != C)
    throw Error("navigator", "a residual navigator needs one prior score per candidate (" + std::to_string(C) + "), got " +
                                 std::to_string(in.prior.size()));
  check_finite(in.prior, "the prior scores");
  return add(logits, reshape(matmul(constant(Tensor::from({C, 1}, in.prior)), prior_gain_), {1, C}));
}

NamedParams NavigatorNet::trainable() const {
  NamedParams p;
  append(p, "init_h.", init_h_.params());
  append(p, "init_c.", init_c_.params());
  if (config_.graph) {
    append(p, "node.", node_embed_.params());
    append(p, "encoder.", encoder_.params());
    append(p, "encoder_norm.", encoder_norm_.params());
    append(p, "query.", query_.params());
  }
  append(p, "lstm.", lstm_.params());
  append(p, "w3.", w3_.params());
  append(p, "w4.", w4_.params());
  append(p, "w5.", w5_.params());
  if (config_.residual) p.emplace_back("prior_gain", prior_gain_);
  return p;
}

NamedParams NavigatorNet::all_params() const {
  NamedParams p = {{"meta", meta_}};
  append(p, "", trainable());
  return p;
}

void NavigatorNet::save(const std::filesystem::path& path) const { save_weights(path, all_params()); }

NavigatorNet NavigatorNet::load(const std::filesystem::path& path) {
  const NamedTensors file = read_weights(path);
  const Tensor* meta = nullptr;
  for (const auto& [name, t] : file)
    if (name == "meta") meta = &t;
  if (!meta) throw Error(path.string(), "missing tensor 'meta' (not a navigator)");
  const std::vector<float>& m = meta->data;
  auto bad = [&] { return Error(path.string(), "tensor 'meta' does not describe a navigator this build reads"); };
  if (!(m.size() == 10 && m[0] == 1.0f) && !(m.size() == 11 && m[0] == kMetaVersion)) throw bad();
  for (size_t i = 1; i < 9; ++i)
    if (!std::isfinite(m[i]) || m[i] < 1 || m[i] > 1e5 || m[i] != std::floor(m[i])) throw bad();
  for (size_t i = 9; i < m.size(); ++i)
    if (m[i] != 0.0f && m[i] != 1.0f) throw bad();
  NavigatorConfig c;
  c.classes = static_cast<int>(m[1]), c.node_dim = static_cast<int>(m[2]), c.candidate_dim = static_cast<int>(m[3]);
  c.current_dim = static_cast<int>(m[4]), c.previous_dim = static_cast<int>(m[5]), c.hidden = static_cast<int>(m[6]);
  c.model_dim = static_cast<int>(m[7]), c.heads = static_cast<int>(m[8]), c.graph = m[9] == 1.0f;
  c.residual = m.size() > 10 && m[10] == 1.0f;
  try {
    check_config(c, path.string());
  } catch (const Error&) {
    throw bad();
  }
  // The stored tensors must have the shapes the meta implies before anything that size is built.
  auto shape_of = [&](const std::string& name) -> Shape {
    for (const auto& [n, t] : file)
      if (n == name) return t.shape;
    return {};
  };
  const std::vector<std::pair<std::string, Shape>> expect = {
      {"init_h.fc0.weight", {c.classes, c.hidden}},
      {"lstm.input.weight", {c.model_dim + c.current_dim + c.previous_dim, 4 * c.hidden}},
      {"w4.weight", {c.candidate_dim, c.model_dim}}};
  for (const auto& [name, shape] : expect)
    if (shape_of(name) != shape) throw bad();
  if (c.graph && shape_of("node.weight") != Shape{c.node_dim, c.model_dim}) throw bad();
  Rng rng(0);
  NavigatorNet net(c, rng);
  net.meta_ = constant(*meta);  // a version 1 file keeps its own meta
  const NamedParams p = net.all_params();
  load_weights(path, p);
  for (const auto& [name, var] : p)
    for (float v : var->value.data)
      if (!std::isfinite(v)) throw Error(path.string(), "tensor '" + name + "' holds a non-finite value");
  return net;
}

Var episode_loss(const std::vector<Var>& logits, const std::vector<int>& teacher) {
  if (logits.empty() || logits.size() != teacher.size()) throw Error("navigator", "one teacher action per step is needed");
  Var total;
  for (size_t t = 0; t < logits.size(); ++t) {
    const Var l = cross_entropy(logits[t], {teacher[t]});
    total = total ? add(total, l) : l;
  }
  return scale(total, 1.0f / static_cast<float>(logits.size()));
}

}  // namespace toponav::models
