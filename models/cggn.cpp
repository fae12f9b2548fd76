#include "models/cggn.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "models/error.h"
#include "models/losses.h"
#include "models/ops.h"
#include "models/weights_io.h"

namespace toponav::models {
namespace {

/// [src existing, src new, dst existing, dst new, one-hot B of src's new index, of dst's].
int edge_features(const CggnConfig& c) { return 4 + 2 * c.new_nodes; }

void check_config(const CggnConfig& c) {
  if (c.classes < 2 || c.max_nodes < 1 || c.new_nodes < 1 || c.hidden < 1 || c.layers < 1 || c.mixtures < 1 ||
      c.node_hidden < 1)
    throw Error("graph predictor", "bad architecture (every size must be positive, at least two classes)");
}

NamedParams config_tensors(const CggnConfig& c) {
  return {{"config.cggn", constant(Tensor::from({7}, {float(c.classes), float(c.max_nodes), float(c.new_nodes),
                                                      float(c.hidden), float(c.layers), float(c.mixtures),
                                                      float(c.node_hidden)}))}};
}

/// MLP whose layers run blocked (large edge batches).
Var blocked_mlp(const MLP& m, const Var& x) {
  Var h = x;
  for (size_t i = 0; i < m.layers.size(); ++i) {
    h = linear_blocked(h, m.layers[i].weight, m.layers[i].bias);
    if (i + 1 < m.layers.size()) h = relu(h);
  }
  return h;
}

/// MLP `m` on the rows [h_s − h_d, f_e] of edges e = (s, d), f the edges' own features (or null).
/// Its first layer is computed per node, W [h_s − h_d; f] = (h W_h)_s − (h W_h)_d + f W_f: the same
/// function as the MLP on the concatenated rows, with a node's product done once rather than once
/// per edge (edges outnumber nodes many times over).
Var difference_mlp(const MLP& m, const Var& h, const std::vector<int>& src, const std::vector<int>& dst, const Var& f) {
  const Linear& first = m.layers.front();
  const int H = h->value.dim(-1), out = first.weight->value.dim(-1);
  const Var proj = linear_blocked(h, slice_rows(first.weight, 0, H), constant(Tensor({out})));
  Var x = sub(gather_rows(proj, src), gather_rows(proj, dst));
  x = f ? add(x, linear_blocked(f, slice_rows(first.weight, H, f->value.dim(-1)), first.bias)) : add_row(x, first.bias);
  for (size_t i = 1; i < m.layers.size(); ++i) x = linear_blocked(relu(x), m.layers[i].weight, m.layers[i].bias);
  return x;
}

/// GRUCell's update with its two linear maps blocked (GRUCell::operator() in the same order).
Var gru_blocked(const GRUCell& cell, const Var& x, const Var& h) {
  const int H = cell.hidden;
  const Var a = linear_blocked(x, cell.input.weight, cell.input.bias);
  const Var b = linear_blocked(h, cell.recurrent.weight, cell.recurrent.bias);
  const Var r = sigmoid(add(slice_cols(a, 0, H), slice_cols(b, 0, H)));
  const Var z = sigmoid(add(slice_cols(a, H, H), slice_cols(b, H, H)));
  const Var n = tanh(add(slice_cols(a, 2 * H, H), mul(r, slice_cols(b, 2 * H, H))));
  return add(mul(one_minus(z), n), mul(z, h));
}

/// The per-graph layout of a batch: node offsets and edges.
struct BatchLayout {
  int nodes = 0;
  std::vector<int> node_offset;           // G + 1
  std::vector<int> observed_rows;         // batch node index of each observed room, graph by graph
  Tensor observed_input;                  // [observed total, input_dim]
  std::vector<int> src, dst;              // message edges
  Tensor edge_features;                   // [E, 4]
  std::vector<int> pair_i, pair_j, pair_graph, pair_offset;  // output pairs
  std::vector<int> new_rows;              // batch node index of every new node, graph by graph
};

BatchLayout layout_of(const std::vector<const CggnGraph*>& graphs, const CggnConfig& c) {
  BatchLayout L;
  const int B = c.new_nodes, C = c.classes, W = c.max_nodes, F = edge_features(c);
  int observed_total = 0;
  L.node_offset.push_back(0);
  for (const CggnGraph* g : graphs) {
    observed_total += g->observed;
    L.node_offset.push_back(L.node_offset.back() + g->observed + B);
  }
  L.nodes = L.node_offset.back();
  L.observed_input = Tensor({observed_total, c.input_dim()});
  std::vector<float> ef;
  int row = 0;
  L.pair_offset.push_back(0);
  for (size_t gi = 0; gi < graphs.size(); ++gi) {
    const CggnGraph& g = *graphs[gi];
    const int base = L.node_offset[gi], n = g.observed, total = n + B;
    auto X = L.observed_input.mat();
    for (int i = 0; i < n; ++i, ++row) {
      L.observed_rows.push_back(base + i);
      for (int k = 0; k < C; ++k) X(row, W + k) = g.features[static_cast<size_t>(i * C + k)];
      X(row, W + C + g.destination) = 1.0f;
      X(row, W + 2 * C) = i == g.current ? 1.0f : 0.0f;
    }
    auto edge = [&](int s, int d) {
      L.src.push_back(base + s), L.dst.push_back(base + d);
      const size_t at = ef.size();
      ef.resize(at + static_cast<size_t>(F), 0.0f);
      ef[at + (s < n ? 0 : 1)] = 1.0f;
      ef[at + (d < n ? 2 : 3)] = 1.0f;
      if (s >= n) ef[at + 4 + static_cast<size_t>(s - n)] = 1.0f;
      if (d >= n) ef[at + 4 + static_cast<size_t>(B + d - n)] = 1.0f;
    };
    for (const auto& [a, b] : g.edges) {
      const int lo = std::min(a, b), hi = std::max(a, b);
      X(row - n + hi, lo) = 1.0f;  // row hi of the lower-triangular adjacency
      edge(a, b), edge(b, a);
    }
    for (int s = 0; s < total; ++s)
      for (int d = 0; d < total; ++d)
        if (s != d && (s >= n || d >= n)) edge(s, d);
    for (int t = 0; t < B; ++t) {
      L.new_rows.push_back(base + n + t);
      for (int j = 0; j < n + t; ++j) {
        L.pair_i.push_back(base + n + t), L.pair_j.push_back(base + j);
        L.pair_graph.push_back(static_cast<int>(gi));
      }
    }
    L.pair_offset.push_back(static_cast<int>(L.pair_i.size()));
  }
  L.edge_features = Tensor::from({static_cast<int>(L.src.size()), F}, std::move(ef));
  return L;
}

// ---- inference without a tape: the same arithmetic on plain matrices ----------------------------

Eigen::Map<const Eigen::RowVectorXf> row_of(const Var& v) {
  return Eigen::Map<const Eigen::RowVectorXf>(v->value.data.data(), static_cast<Eigen::Index>(v->value.size()));
}

/// y = x W + b for row-major x [M, K], W [K, N] with N a multiple of 8, on AVX2 + FMA: blocks of
/// R rows × 32 columns held in registers (R · 4 accumulators), x's entries broadcast, each row of W
/// loaded once per block. Every y element is b + Σ_k x_ik w_kj in k order, whatever the blocking.
template <int R, int V>
__attribute__((target("avx2,fma"), always_inline)) inline void dense_block(const float* x, const float* w,
                                                                          const float* b, float* y, int i0, int K,
                                                                          int N, int n0) {
  __m256 acc[R][V];
  for (int r = 0; r < R; ++r)
    for (int j = 0; j < V; ++j) acc[r][j] = _mm256_loadu_ps(b + n0 + 8 * j);
  for (int k = 0; k < K; ++k) {
    const float* wk = w + static_cast<size_t>(k) * N + n0;
    __m256 wv[V];
    for (int j = 0; j < V; ++j) wv[j] = _mm256_loadu_ps(wk + 8 * j);
    for (int r = 0; r < R; ++r) {
      const __m256 a = _mm256_set1_ps(x[static_cast<size_t>(i0 + r) * K + k]);
      for (int j = 0; j < V; ++j) acc[r][j] = _mm256_fmadd_ps(a, wv[j], acc[r][j]);
    }
  }
  for (int r = 0; r < R; ++r)
    for (int j = 0; j < V; ++j) _mm256_storeu_ps(y + static_cast<size_t>(i0 + r) * N + n0 + 8 * j, acc[r][j]);
}

template <int V>
__attribute__((target("avx2,fma"))) void dense_strip(const float* x, const float* w, const float* b, float* y, int M,
                                                    int K, int N, int n0) {
  int i = 0;
  for (; i + 3 <= M; i += 3) dense_block<3, V>(x, w, b, y, i, K, N, n0);
  for (; i < M; ++i) dense_block<1, V>(x, w, b, y, i, K, N, n0);
}

__attribute__((target("avx2,fma"))) void dense_avx2(const float* x, const float* w, const float* b, float* y, int M,
                                                   int K, int N) {
  for (int n0 = 0; n0 < N; n0 += 32) {
    switch (std::min(4, (N - n0) / 8)) {
      case 4: dense_strip<4>(x, w, b, y, M, K, N, n0); break;
      case 3: dense_strip<3>(x, w, b, y, M, K, N, n0); break;
      case 2: dense_strip<2>(x, w, b, y, M, K, N, n0); break;
      default: dense_strip<1>(x, w, b, y, M, K, N, n0); break;
    }
  }
}

bool has_avx2_fma() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}

/// x W + b (inference): the AVX2 kernel where the CPU has it and N suits it, else Eigen.
/// w: row-major [x.cols(), N]; b: N values.
Matrix dense_xwb(const Matrix& x, const float* w, int N, const float* b) {
  const int M = static_cast<int>(x.rows()), K = static_cast<int>(x.cols());
  if (has_avx2_fma() && N % 8 == 0) {
    Matrix y(M, N);
    dense_avx2(x.data(), w, b, y.data(), M, K, N);
    return y;
  }
  Matrix y = x * ConstMatrixMap(w, K, N);
  y.rowwise() += Eigen::Map<const Eigen::RowVectorXf>(b, N);
  return y;
}

Matrix dense(const Matrix& x, const Linear& l) {
  return dense_xwb(x, l.weight->value.data.data(), l.weight->value.dim(-1), l.bias->value.data.data());
}

Matrix sigmoid_of(const Matrix& x) { return (1.0f / (1.0f + (-x.array()).exp())).matrix(); }

/// Edge features as their few distinct rows and, per edge, which one it is.
struct EdgePatterns {
  Matrix rows;
  std::vector<int> of_edge;
};

EdgePatterns edge_patterns(const Tensor& features) {
  EdgePatterns p;
  const auto F = features.mat();
  std::map<std::vector<float>, int> index;
  std::vector<std::vector<float>> distinct;
  for (Eigen::Index e = 0; e < F.rows(); ++e) {
    std::vector<float> row(F.row(e).data(), F.row(e).data() + F.cols());
    auto [it, fresh] = index.try_emplace(row, static_cast<int>(distinct.size()));
    if (fresh) distinct.push_back(std::move(row));
    p.of_edge.push_back(it->second);
  }
  p.rows.resize(static_cast<Eigen::Index>(distinct.size()), F.cols());
  for (size_t i = 0; i < distinct.size(); ++i)
    p.rows.row(static_cast<Eigen::Index>(i)) = Eigen::Map<const Eigen::RowVectorXf>(distinct[i].data(), F.cols());
  return p;
}

/// difference_mlp on plain matrices; f W_f + b is computed once per distinct edge feature row.
Matrix difference_mlp_infer(const MLP& m, const Matrix& h, const std::vector<int>& src, const std::vector<int>& dst,
                            const EdgePatterns* f) {
  const auto W = m.layers.front().weight->value.mat();
  const int H = static_cast<int>(h.cols());
  const std::vector<float> zero(static_cast<size_t>(W.cols()), 0.0f);
  const Matrix proj = dense_xwb(h, W.data(), static_cast<int>(W.cols()), zero.data());  // W's first H rows
  Matrix x(static_cast<Eigen::Index>(src.size()), W.cols());
  for (size_t e = 0; e < src.size(); ++e) x.row(static_cast<Eigen::Index>(e)) = proj.row(src[e]) - proj.row(dst[e]);
  if (f) {
    const Matrix fw = dense_xwb(f->rows, W.data() + static_cast<size_t>(H) * W.cols(), static_cast<int>(W.cols()),
                                m.layers.front().bias->value.data.data());  // W's last rows: f W_f + b
    for (size_t e = 0; e < src.size(); ++e) x.row(static_cast<Eigen::Index>(e)) += fw.row(f->of_edge[e]);
  } else {
    x.rowwise() += row_of(m.layers.front().bias);
  }
  for (size_t i = 1; i < m.layers.size(); ++i) x = dense(x.cwiseMax(0.0f), m.layers[i]);
  return x;
}

Matrix gru_infer(const GRUCell& cell, const Matrix& x, const Matrix& h) {
  const int H = cell.hidden;
  const Matrix a = dense(x, cell.input), b = dense(h, cell.recurrent);
  const Matrix r = sigmoid_of(a.leftCols(H) + b.leftCols(H));
  const Matrix z = sigmoid_of(a.middleCols(H, H) + b.middleCols(H, H));
  const Matrix n = (a.rightCols(H) + r.cwiseProduct(b.rightCols(H))).array().tanh().matrix();
  return ((1.0f - z.array()) * n.array() + z.array() * h.array()).matrix();
}

Matrix mlp_infer(const MLP& m, Matrix x) {
  for (size_t i = 0; i < m.layers.size(); ++i) {
    x = dense(x, m.layers[i]);
    if (i + 1 < m.layers.size()) x = x.cwiseMax(0.0f);
  }
  return x;
}

}  // namespace

void check_graph(const CggnGraph& g, const CggnConfig& c, const std::string& where) {
  if (g.observed < 1 || g.observed > c.max_nodes)
    throw Error(where, std::to_string(g.observed) + " observed rooms (the network takes 1 to " +
                           std::to_string(c.max_nodes) + ")");
  if (g.features.size() != static_cast<size_t>(g.observed * c.classes)) throw Error(where, "feature size mismatch");
  for (float v : g.features)
    if (!std::isfinite(v)) throw Error(where, "non-finite room-class probability");
  if (g.current < 0 || g.current >= g.observed) throw Error(where, "current room out of range");
  if (g.destination < 0 || g.destination >= c.classes) throw Error(where, "destination class out of range");
  for (const auto& [a, b] : g.edges)
    if (a < 0 || b < 0 || a >= g.observed || b >= g.observed || a == b) throw Error(where, "bad room edge");
}

float CggnPrediction::edge_probability(size_t p) const {
  double s = 0.0;
  for (size_t k = 0; k < alpha.size(); ++k) s += static_cast<double>(alpha[k]) * theta[p][k];
  return static_cast<float>(s);
}

std::vector<bool> CggnPrediction::sample_edges(Rng& rng) const {
  double u = rng.uniform(), acc = 0.0;
  size_t k = alpha.size() - 1;
  for (size_t i = 0; i < alpha.size(); ++i)
    if (u < (acc += alpha[i])) {
      k = i;
      break;
    }
  std::vector<bool> e(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) e[p] = rng.uniform() < theta[p][k];
  return e;
}

Cggn::Cggn(CggnConfig config, Rng& rng)
    : config_((check_config(config), config)),
      embed_(config_.input_dim(), config_.hidden, rng, Init::kXavier),
      node_head_({config_.hidden, config_.node_hidden, config_.node_hidden, config_.classes}, rng),
      theta_head_({config_.hidden, config_.hidden, config_.mixtures}, rng),
      alpha_head_({config_.hidden, config_.hidden, config_.mixtures}, rng) {
  const int H = config_.hidden, in = H + edge_features(config_);
  for (int r = 0; r < config_.layers; ++r)
    rounds_.push_back({MLP({in, H, H}, rng), MLP({in, H, H}, rng), GRUCell(H, H, rng)});
}

NamedParams Cggn::trainable() const {
  NamedParams out;
  append(out, "embed.", embed_.params());
  for (size_t r = 0; r < rounds_.size(); ++r) {
    const std::string p = "round" + std::to_string(r) + ".";
    append(out, p + "message.", rounds_[r].message.params());
    append(out, p + "gate.", rounds_[r].gate.params());
    append(out, p + "update.", rounds_[r].update.params());
  }
  append(out, "node_head.", node_head_.params());
  append(out, "theta_head.", theta_head_.params());
  append(out, "alpha_head.", alpha_head_.params());
  return out;
}

NamedParams Cggn::all_params() const {
  NamedParams all = config_tensors(config_);
  append(all, "", trainable());
  return all;
}

void Cggn::save(const std::filesystem::path& path) const { save_weights(path, all_params()); }

Cggn Cggn::load(const std::filesystem::path& path) {
  const std::string where = path.string();
  CggnConfig c;
  bool found = false;
  const NamedTensors tensors = read_weights(path);
  for (const auto& [name, t] : tensors) {
    if (name != "config.cggn") continue;
    if (t.size() != 7) throw Error(where, "bad 'config.cggn'");
    int v[7];
    for (int i = 0; i < 7; ++i) {
      if (!(t[i] >= 1.0f && t[i] < 1e5f) || std::floor(t[i]) != t[i]) throw Error(where, "bad value in 'config.cggn'");
      v[i] = static_cast<int>(t[i]);
    }
    c = {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
    found = true;
  }
  if (!found) throw Error(where, "not a graph predictor (no config.cggn)");
  try {
    check_config(c);
  } catch (const Error& e) {
    throw Error(where, e.what());
  }
  // the stored shapes must be the config's before a network of that size is built
  auto shape_of = [&](const std::string& n) -> Shape {
    for (const auto& [name, t] : tensors)
      if (name == n) return t.shape;
    throw Error(where, "no tensor '" + n + "'");
  };
  if (shape_of("embed.weight") != Shape{c.input_dim(), c.hidden} ||
      shape_of("round0.message.fc0.weight") != Shape{c.hidden + edge_features(c), c.hidden})
    throw Error(where, "tensor shapes do not match its config.cggn");
  Rng rng(0);
  Cggn m(c, rng);
  load_weights(path, m.all_params());
  return m;
}

CggnBatchOutput Cggn::forward(const std::vector<const CggnGraph*>& graphs) const {
  const BatchLayout L = layout_of(graphs, config_);
  const Var e = constant(L.edge_features);
  // h⁰: the embedding for observed rooms, zeros for new ones
  Var h = scatter_add_rows(linear_blocked(constant(L.observed_input), embed_.weight, embed_.bias), L.observed_rows,
                           L.nodes);
  for (const Round& r : rounds_) {
    const Var m = mul(difference_mlp(r.message, h, L.src, L.dst, e), sigmoid(difference_mlp(r.gate, h, L.src, L.dst, e)));
    h = gru_blocked(r.update, scatter_add_rows(m, L.dst, L.nodes), h);
  }
  CggnBatchOutput out;
  out.node_logits = blocked_mlp(node_head_, gather_rows(h, L.new_rows));
  out.edge_logits = difference_mlp(theta_head_, h, L.pair_i, L.pair_j, nullptr);
  out.mixture_logits = scatter_add_rows(difference_mlp(alpha_head_, h, L.pair_i, L.pair_j, nullptr), L.pair_graph,
                                        static_cast<int>(graphs.size()));
  out.pair_offset = L.pair_offset;
  return out;
}

Var Cggn::loss(const CggnBatchOutput& out, const std::vector<const CggnGraph*>& graphs,
               const std::vector<const CggnTarget*>& targets, float* node_loss, float* edge_loss) const {
  const int B = config_.new_nodes;
  std::vector<int> rows, labels;
  Var edges;
  int counted = 0;
  for (size_t g = 0; g < graphs.size(); ++g) {
    const CggnTarget& t = *targets[g];
    const int n = graphs[g]->observed;
    const int valid = std::min(B, static_cast<int>(t.classes.size()));
    std::vector<int> pair_rows;
    std::vector<float> y;
    int p = out.pair_offset[g];
    for (int i = 0; i < B; ++i) {
      if (i < valid) {
        rows.push_back(static_cast<int>(g) * B + i), labels.push_back(t.classes[static_cast<size_t>(i)]);
        for (int j = 0; j < n + i; ++j) {
          pair_rows.push_back(p + j);
          const auto& l = t.links[static_cast<size_t>(i)];
          y.push_back(std::find(l.begin(), l.end(), j) != l.end() ? 1.0f : 0.0f);
        }
      }
      p += n + i;
    }
    if (valid == 0) continue;
    const Var nll = mixture_bernoulli_nll(gather_rows(out.mixture_logits, {static_cast<int>(g)}),
                                          gather_rows(out.edge_logits, std::move(pair_rows)), y);
    edges = edges ? add(edges, nll) : nll;
    ++counted;
  }
  if (rows.empty()) throw Error("graph predictor", "a training batch without a single target node");
  const Var node = cross_entropy(gather_rows(out.node_logits, rows), labels);
  const Var edge = scale(edges, 1.0f / static_cast<float>(counted));
  if (node_loss) *node_loss = node->value[0];
  if (edge_loss) *edge_loss = edge->value[0];
  return add(node, edge);
}

Cggn::Logits Cggn::infer(const CggnGraph& graph) const {
  const BatchLayout L = layout_of({&graph}, config_);
  const EdgePatterns e = edge_patterns(L.edge_features);
  Matrix h = Matrix::Zero(L.nodes, config_.hidden);
  const Matrix h0 = dense(L.observed_input.mat(), embed_);
  for (size_t i = 0; i < L.observed_rows.size(); ++i) h.row(L.observed_rows[i]) += h0.row(static_cast<Eigen::Index>(i));
  for (const Round& r : rounds_) {
    const Matrix m = difference_mlp_infer(r.message, h, L.src, L.dst, &e)
                         .cwiseProduct(sigmoid_of(difference_mlp_infer(r.gate, h, L.src, L.dst, &e)));
    Matrix agg = Matrix::Zero(L.nodes, config_.hidden);
    for (size_t k = 0; k < L.dst.size(); ++k) agg.row(L.dst[k]) += m.row(static_cast<Eigen::Index>(k));
    h = gru_infer(r.update, agg, h);
  }
  Logits out;
  Matrix fresh(static_cast<Eigen::Index>(L.new_rows.size()), h.cols());
  for (size_t i = 0; i < L.new_rows.size(); ++i) fresh.row(static_cast<Eigen::Index>(i)) = h.row(L.new_rows[i]);
  out.nodes = mlp_infer(node_head_, fresh);
  out.edges = difference_mlp_infer(theta_head_, h, L.pair_i, L.pair_j, nullptr);
  out.mixture = difference_mlp_infer(alpha_head_, h, L.pair_i, L.pair_j, nullptr).colwise().sum();
  return out;
}

CggnPrediction Cggn::predict(const CggnGraph& graph) const {
  check_graph(graph, config_, "graph predictor");
  const Logits out = infer(graph);
  const int B = config_.new_nodes, C = config_.classes, K = config_.mixtures, n = graph.observed;
  CggnPrediction p;
  p.observed = n;
  const Matrix& logits = out.nodes;
  for (int t = 0; t < B; ++t) {
    std::vector<float> row(static_cast<size_t>(C));
    const float top = logits.row(t).maxCoeff();
    double s = 0.0;
    for (int c = 0; c < C; ++c) s += row[static_cast<size_t>(c)] = std::exp(logits(t, c) - top);
    for (float& v : row) v = static_cast<float>(v / s);
    p.node_probs.push_back(std::move(row));
  }
  const Matrix& mix = out.mixture;
  const float top = mix.row(0).maxCoeff();
  double s = 0.0;
  p.alpha.resize(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) s += p.alpha[static_cast<size_t>(k)] = std::exp(mix(0, k) - top);
  for (float& v : p.alpha) v = static_cast<float>(v / s);
  const Matrix& th = out.edges;
  int row = 0;
  for (int t = 0; t < B; ++t)
    for (int j = 0; j < n + t; ++j, ++row) {
      p.pairs.emplace_back(t, j);
      std::vector<float> v(static_cast<size_t>(K));
      for (int k = 0; k < K; ++k) v[static_cast<size_t>(k)] = 1.0f / (1.0f + std::exp(-th(row, k)));
      p.theta.push_back(std::move(v));
    }
  return p;
}

}  // namespace toponav::models
