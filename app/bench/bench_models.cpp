// toponav bench: the learned models — training steps, inference of each shipped network.
#include <array>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/bench/bench_common.h"
#include "app/resources.h"
#include "engine/learned_perception.h"
#include "engine/learned_prediction.h"
#include "engine/predictor_training.h"
#include "engine/room_classifier_input.h"
#include "engine/view_features.h"
#include "models/cggn.h"
#include "models/conv.h"
#include "models/layers.h"
#include "models/losses.h"
#include "models/ops.h"
#include "models/optim.h"
#include "models/parallel.h"
#include "models/room_classifier_training.h"
#include "models/same_room.h"
#include "models/view_net.h"
#include "sim/procgen/generator.h"
#include "sim/render/panorama_renderer.h"
#include "sim/room_graph.h"

namespace toponav::app {
namespace {

// ---- models/: training-step costs ---------------------------------------------------------------

/// Conv2d 3×3 (16 → 32 channels, padding 1) forward and backward on a batch of 8 images of
/// 16×64×128; arg 0 = threads (models::parallel_for over the batch).
void bm_conv2d_fwd_bwd(benchmark::State& state) {
  models::set_num_threads(static_cast<int>(state.range(0)));
  models::Rng rng(0);
  const models::Conv2d conv(16, 32, {3, 1, 1}, rng);
  const models::Var x = models::constant(models::init_tensor({8, 16, 64, 128}, 1, 1, models::Init::kXavier, rng));
  for (auto _ : state) {
    models::zero_grad({conv.weight, conv.bias});
    models::backward(models::mean(conv(x)));
    benchmark::DoNotOptimize(conv.weight->grad.data.data());
  }
  models::set_num_threads(0);
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations() * 8), benchmark::Counter::kIsRate);
}

/// One Adam step of an MLP 512-256-128-2 on a batch of 64 (forward, cross-entropy, backward, update).
void bm_mlp_step(benchmark::State& state) {
  models::Rng rng(0);
  const models::MLP mlp({512, 256, 128, 2}, rng);
  models::Adam opt(models::values_of(mlp.params()));
  const models::Var x = models::constant(models::init_tensor({64, 512}, 1, 1, models::Init::kXavier, rng));
  std::vector<int> y(64);
  for (size_t i = 0; i < y.size(); ++i) y[i] = static_cast<int>(i % 2);
  for (auto _ : state) {
    opt.zero_grad();
    models::backward(models::cross_entropy(mlp(x), y));
    opt.step();
  }
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(state.iterations() * 64), benchmark::Counter::kIsRate);
}

/// Same-room scores of one new camera against 16 earlier ones (both orders each, as the agent
/// scores them; 1 thread): the shipped same-room MLP, or a fresh default one.
void bm_same_room_scores(benchmark::State& state) {
  const auto f = resources_dir() / "models" / engine::kSameRoomFile;
  models::Rng rng(0);
  const models::SameRoomNet net = std::filesystem::exists(f) ? models::SameRoomNet::load(f) : models::SameRoomNet({}, rng);
  const size_t F = static_cast<size_t>(net.config().feature_dim), A = static_cast<size_t>(net.config().appearance_dim);
  std::vector<float> feats(17 * F), colours(17 * A);  // colours: the shipped net compares them
  for (float& v : feats) v = static_cast<float>(rng.normal());
  for (float& v : colours) v = static_cast<float>(rng.uniform());
  auto camera = [&](size_t i, std::array<float, 3> at) { return models::CameraInput{feats.data() + i * F, at, colours.data() + i * A}; };
  std::vector<models::CameraInput> others;
  for (int i = 1; i <= 16; ++i) others.push_back(camera(static_cast<size_t>(i), {float(i), 0.5f * i, 1.5f}));
  const models::CameraInput here = camera(0, {0, 0, 1.5f});
  for (auto _ : state) benchmark::DoNotOptimize(net.scores(here, others).data());
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(state.iterations() * 16), benchmark::Counter::kIsRate);
}

/// The shipped room classifier (resources/models), or the default architecture when none is shipped.
models::RoomClassifier bench_room_classifier() {
  const auto f = resources_dir() / "models" / engine::kRoomClassifierFile;
  if (std::filesystem::exists(f)) return models::RoomClassifier::load(f);
  std::fprintf(stderr, "bench: %s missing; timing a fresh default room classifier\n", f.c_str());
  return models::RoomClassifier(models::RoomClassifierConfig{});
}

/// Room-classifier inference on one lit 512×256 panorama of the bench building (box filter to
/// the input size, forward, softmax, spread onto region codes), 1 thread.
void bm_room_classifier_infer(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  models::set_num_threads(1);
  const models::RoomClassifier model = bench_room_classifier();
  const sim::PanoramaRenderer r(*b);
  const sim::RenderOutput pano = r.render_panorama(b->nav.viewpoints.front().position.cast<float>(), 0.0, 512, 256);
  for (auto _ : state) benchmark::DoNotOptimize(engine::classify_panorama(model, pano).feature.data());
  models::set_num_threads(0);
}

/// The views towards 5 candidates of one panorama with the shipped view model: rows pooled from
/// the classifier's feature map (already computed for the camera), then one MLP pass; 1 thread.
void bm_views_5_candidates(benchmark::State& state, std::shared_ptr<const sim::Building> b) {
  models::set_num_threads(1);
  const models::RoomClassifier model = bench_room_classifier();
  const auto f = resources_dir() / "models" / engine::kViewModelFile;
  models::Rng rng(0);
  models::ViewNetConfig vc;
  vc.input_dim = engine::view_row_dim(model.feature_dim());
  vc.classes = model.classes();
  const models::ViewNet net = std::filesystem::exists(f) ? models::ViewNet::load(f) : models::ViewNet(vc, rng);
  const sim::PanoramaRenderer r(*b);
  const sim::RenderOutput pano = r.render_panorama(b->nav.viewpoints.front().position.cast<float>(), 0.0, 512, 256);
  const engine::RoomClassification c = engine::classify_panorama(model, pano);
  std::vector<sim::Candidate> cands(5);
  for (int i = 0; i < 5; ++i) cands[static_cast<size_t>(i)].heading = 1.2 * i, cands[static_cast<size_t>(i)].distance = 1.0 + i;
  for (auto _ : state) benchmark::DoNotOptimize(engine::classify_views(net, c.map, cands, &c.fine_map).data());
  models::set_num_threads(0);
}

/// Room-classifier training throughput (the shipped architecture, batch 32, focal loss, Adam,
/// augmentation): one epoch over 64 random images per iteration; arg 0 = threads.
void bm_room_classifier_train(benchmark::State& state) {
  models::set_num_threads(static_cast<int>(state.range(0)));
  const models::RoomClassifierConfig cfg = bench_room_classifier().config();
  models::ImageSet data;
  data.width = cfg.width, data.height = cfg.height;
  models::Rng rng(0);
  for (int i = 0; i < 64; ++i) {
    for (size_t k = 0; k < data.image_values(); ++k) data.sums.push_back(static_cast<uint16_t>(rng.index(256)));
    data.labels.push_back(i % cfg.num_classes());
  }
  models::RoomClassifier model(cfg, 0);
  models::RoomTrainConfig t;
  t.epochs = 1;
  for (auto _ : state) models::train_room_classifier(model, data, t);
  models::set_num_threads(0);
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations() * 64), benchmark::Counter::kIsRate);
}

/// The shipped graph predictor (resources/models), or the default architecture when none is shipped.
models::Cggn bench_predictor() {
  const auto f = resources_dir() / "models" / engine::kPredictorFile;
  if (std::filesystem::exists(f)) return models::Cggn::load(f);
  std::fprintf(stderr, "bench: %s missing; timing a fresh default graph predictor\n", f.c_str());
  models::Rng rng(0);
  return models::Cggn(models::CggnConfig{}, rng);
}

/// CGGN inference (the agent's call) on a 30-room observed graph — a tree of walked rooms with
/// fused soft distributions — generating B rooms, 1 thread.
void bm_cggn_infer_30_rooms(benchmark::State& state) {
  models::set_num_threads(1);
  const models::Cggn net = bench_predictor();
  const int C = net.config().classes;
  models::Rng rng(1);
  models::CggnGraph g;
  g.observed = 30;
  for (int i = 1; i < 30; ++i) g.edges.emplace_back(rng.index(i), i);
  for (int i = 0; i < 30; ++i) {
    std::vector<float> p(static_cast<size_t>(C));
    double s = 0;
    for (float& v : p) s += v = static_cast<float>(std::exp(2.0 * rng.normal()));
    for (float& v : p) g.features.push_back(static_cast<float>(v / s));
  }
  g.current = 29;
  g.destination = 3;
  for (auto _ : state) benchmark::DoNotOptimize(net.predict(g).node_probs.data());
  models::set_num_threads(0);
  state.counters["nodes"] = net.config().new_nodes;
}

/// CGGN training throughput: Adam steps of 60 samples drawn from the bench building's room graph
/// and 4 more generated ones (sampling included, as `train predictor`); arg 0 = threads.
void bm_cggn_train(benchmark::State& state, Furniture furniture) {
  models::set_num_threads(static_cast<int>(state.range(0)));
  std::vector<engine::PredictorGraph> graphs;
  for (int seed = 0; seed < 5; ++seed) {
    const sim::Building b = sim::generate_building("train", seed, 0, *furniture);
    graphs.push_back(engine::predictor_graph(sim::RoomGraph(b.nav), b.id));
  }
  engine::PredictorTraining opt;
  opt.iterations = 1;
  const models::CggnConfig cfg = bench_predictor().config();
  for (auto _ : state) benchmark::DoNotOptimize(engine::train_predictor(graphs, {}, cfg, opt, nullptr).config().hidden);
  models::set_num_threads(0);
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(state.iterations() * opt.batch), benchmark::Counter::kIsRate);
}

}  // namespace

void register_model_benchmarks(std::shared_ptr<const sim::Building> b, Furniture furniture) {
  benchmark::RegisterBenchmark("models/conv2d_3x3_16to32_8x64x128_fwd_bwd/threads", bm_conv2d_fwd_bwd)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/mlp_512_256_128_2_batch64_adam_step", bm_mlp_step)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/same_room_16_pairs_1thread", bm_same_room_scores)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/room_classifier_infer_512x256_1thread", bm_room_classifier_infer, b)
      ->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/views_5_candidates_1thread", bm_views_5_candidates, b)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/room_classifier_train_batch32/threads", bm_room_classifier_train)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/cggn_infer_30_rooms_1thread", bm_cggn_infer_30_rooms)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("models/cggn_train_step_batch60/threads", bm_cggn_train, furniture)
      ->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
}

}  // namespace toponav::app
