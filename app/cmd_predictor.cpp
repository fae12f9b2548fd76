// toponav train predictor / eval-predictor: the CGGN graph predictor (models/cggn.h) on room
// graphs of building folders (engine/predictor_data.h), scored the paper's way next to the
// type-Markov chain (engine/predictor_eval.h). docs/prediction.md.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/resources.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_path.h"
#include "engine/learned_prediction.h"
#include "engine/predictor_eval.h"
#include "engine/predictor_training.h"
#include "engine/type_markov.h"
#include "models/parallel.h"
#include "ui/image_output.h"
#include "ui/perception_plots.h"

namespace toponav::app {
namespace fs = std::filesystem;

namespace {
fs::path curve_path(const fs::path& weights) {
  return weights.parent_path() / (weights.stem().string() + "_loss.png");
}
fs::path shipped_predictor_file() { return resources_dir() / "models" / engine::kPredictorFile; }
}  // namespace

int cmd_train_predictor(const TrainArgs& a) {
  const TrainPredictorArgs& p = a.predictor;
  const fs::path out = a.out, curve = curve_path(out);
  toponav::check_output_file(curve, toponav::OutputKind::kPng);
  std::optional<models::Cggn> init;
  if (!p.init.empty()) {
    init.emplace(models::Cggn::load(p.init));
    engine::check_predictor_classes(*init, p.init);
  }
  models::CggnConfig cfg = init ? init->config() : models::CggnConfig{};
  auto size = [&](const char* flag, int given, int& field) {
    if (!given) return;
    if (init && given != field)
      throw toponav::Error(p.init, std::string("has ") + flag + " " + std::to_string(field) + ", not " +
                                       std::to_string(given) + " (a net started from it keeps its sizes)");
    field = given;
  };
  size("--hidden", p.hidden, cfg.hidden);
  size("--layers", p.layers, cfg.layers);
  size("--mixtures", p.mixtures, cfg.mixtures);
  size("--nodes", p.nodes, cfg.new_nodes);
  const auto train = engine::load_predictor_graphs(a.buildings);
  const auto val = p.val.empty() ? std::vector<engine::PredictorGraph>{} : engine::load_predictor_graphs(p.val);
  models::set_num_threads(a.perception.threads);
  engine::PredictorTraining opt;
  opt.seed = a.seed;
  if (p.iterations) opt.iterations = p.iterations;
  if (p.soft_share >= 0) opt.samples.soft_share = p.soft_share;
  if (p.shortest_share >= 0) opt.samples.shortest_share = p.shortest_share;
  if (p.nearest_share >= 0) opt.samples.nearest_share = p.nearest_share;
  opt.lr_final = static_cast<float>(p.lr_final);
  opt.weight_decay = static_cast<float>(p.weight_decay);
  const bool quiet = a.perception.quiet;
  char schedule[128] = "";  // only what differs from the paper's constant-rate plain Adam
  if (opt.lr_final < 1.0f || opt.weight_decay > 0.0f)
    std::snprintf(schedule, sizeof schedule, ", step size %g to %g (cosine), weight decay %g", opt.lr,
                  opt.lr * opt.lr_final, opt.weight_decay);
  std::fprintf(stderr, "train predictor: %zu train graphs%s, hidden %d, R %d, K %d, B %d, %d iterations of %d%s%s\n",
               train.size(), val.empty() ? "" : (", " + std::to_string(val.size()) + " validation graphs").c_str(),
               cfg.hidden, cfg.layers, cfg.mixtures, cfg.new_nodes, opt.iterations, opt.batch, schedule,
               init ? (", from " + p.init).c_str() : "");
  engine::PredictorTrainLog log;
  const auto progress = [&](int it, const engine::PredictorTrainLog& l) {
    if (quiet) return;
    double mean = 0.0;
    const size_t n = std::min<size_t>(l.batch_loss.size(), static_cast<size_t>(opt.val_every));
    for (size_t i = l.batch_loss.size() - n; i < l.batch_loss.size(); ++i) mean += l.batch_loss[i];
    std::fprintf(stderr, "train predictor: iteration %d/%d loss %.3f (last %zu)%s, %.0f samples/s, %.0f s\n", it,
                 opt.iterations, mean / std::max<size_t>(n, 1), n,
                 l.val_loss.empty() ? "" : (", validation " + std::to_string(l.val_loss.back())).c_str(),
                 l.samples_per_second, l.seconds);
  };
  const models::Cggn net = init ? engine::train_predictor(train, val, std::move(*init), opt, &log, progress)
                                : engine::train_predictor(train, val, cfg, opt, &log, progress);
  net.save(out);
  std::vector<float> points = log.val_loss;
  if (points.empty())  // no validation set: the training loss's mean per val_every iterations
    for (size_t s = 0; s < log.batch_loss.size(); s += static_cast<size_t>(opt.val_every)) {
      double m = 0.0;
      size_t n = 0;
      for (size_t i = s; i < log.batch_loss.size() && i < s + static_cast<size_t>(opt.val_every); ++i) m += log.batch_loss[i], ++n;
      points.push_back(static_cast<float>(m / static_cast<double>(n)));
    }
  const std::string title = "CGGN loss (node CE + edge MoB NLL), seed " + std::to_string(a.seed) + ", " +
                            std::to_string(opt.iterations) + " iterations of " + std::to_string(opt.batch) + schedule;
  ui::write_png_atomically(ui::draw_loss_curve(log.batch_loss, points, title,
                                               "iterations / " + std::to_string(opt.val_every),
                                               log.val_loss.empty() ? "mean" : "validation"),
                           curve);
  std::fprintf(stderr, "train predictor: %.0f s (%.0f samples/s) -> %s, %s\n", log.seconds, log.samples_per_second,
               out.c_str(), curve.c_str());
  return 0;
}

int cmd_eval_predictor(const EvalPredictorArgs& a) {
  toponav::check_output_file(a.out, toponav::OutputKind::kJson);
  const fs::path weights = a.weights.empty() ? shipped_predictor_file() : fs::path(a.weights);
  const models::Cggn net = models::Cggn::load(weights);
  engine::check_predictor_classes(net, weights);
  if (net.config().new_nodes != a.nodes)
    throw toponav::Error(weights.string(), "generates " + std::to_string(net.config().new_nodes) + " rooms, not --nodes " +
                                               std::to_string(a.nodes) + " (train with --nodes " + std::to_string(a.nodes) + ")");
  const fs::path markov_file = a.markov.empty() ? resources_dir() / "type_markov.json" : fs::path(a.markov);
  const engine::TypeMarkovTable table = engine::load_type_markov(markov_file);
  const auto graphs = engine::load_predictor_graphs(a.buildings);
  if (a.threads) models::set_num_threads(a.threads);
  const engine::PredictorEvaluation e = engine::evaluate_predictor(graphs, net, table.probabilities(), a.samples, a.seed);
  auto scores = [](const engine::PredictorScores& s) {
    return nlohmann::json{{"node_top1", s.node_top1}, {"node_top5", s.node_top5}, {"edge_accuracy", s.edge_accuracy},
                          {"edge_recall", s.edge_recall}};
  };
  const nlohmann::json j = {{"samples", e.samples},
                            {"nodes", e.nodes},
                            {"buildings", graphs.size()},
                            {"seed", a.seed},
                            {"weights", weights.string()},
                            {"markov", markov_file.string()},
                            {"cggn", scores(e.cggn)},
                            {"type_markov", scores(e.type_markov)},
                            {"baseline", scores(e.type_markov)}};  // DESIGN's Conventions name it so too
  toponav::write_file_atomically(a.out, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  std::printf("eval-predictor: %d samples, B = %d, %zu buildings\n", e.samples, e.nodes, graphs.size());
  std::printf("  cggn        node top-1 %.1f  top-5 %.1f  edge accuracy %.1f  recall %.1f\n", e.cggn.node_top1,
              e.cggn.node_top5, e.cggn.edge_accuracy, e.cggn.edge_recall);
  std::printf("  type-markov node top-1 %.1f  top-5 %.1f  edge accuracy %.1f  recall %.1f\n", e.type_markov.node_top1,
              e.type_markov.node_top5, e.type_markov.edge_accuracy, e.type_markov.edge_recall);
  std::printf("  -> %s\n", a.out.c_str());
  return 0;
}

}  // namespace toponav::app
