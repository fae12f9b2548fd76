// toponav experiment area-goal-rooms: the supplementary's Area-Goal experiment on room graphs
// (engine/room_navigation.h; docs/navigation.md). It trains what the rows need on --train — a
// CGGN (unless --predictor names one) and one navigator per learned row, by student forcing —
// then runs every row on every episode of --eval and writes DIR/table.json, DIR/table.md and
// the trained weights with their loss curves under DIR/models/.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "core/output_path.h"
#include "engine/learned_prediction.h"
#include "engine/predictor_training.h"
#include "engine/room_navigation.h"
#include "models/parallel.h"
#include "sim/error.h"
#include "sim/json_file.h"
#include "ui/image_output.h"
#include "ui/perception_plots.h"

namespace toponav::app {
namespace fs = std::filesystem;

const std::vector<std::string>& area_goal_room_rows() {
  static const std::vector<std::string> rows = {"random", "baseline", "obs_graph", "full", "baseline_star", "full_star",
                                                "rule_dfs_prior"};
  return rows;
}

namespace {

struct RowSpec {
  enum Kind { kRandom, kLearned, kRule } kind = kLearned;
  bool perfect = false, graph = false, predictor = false, map_rule = false;
  std::string what;  //!< for table.md
};

RowSpec row_spec(const std::string& row, bool map_rule) {
  if (row == "random") return {RowSpec::kRandom, false, false, false, false, "uniform among adjacent rooms and STOP"};
  if (row == "rule_dfs_prior") return {RowSpec::kRule, true, false, false, true, "depth first, neighbours by the type prior, true types"};
  const bool star = row.size() > 5 && row.substr(row.size() - 5) == "_star";
  const std::string base = star ? row.substr(0, row.size() - 5) : row;
  RowSpec s;
  s.perfect = star;
  s.graph = base != "baseline";
  s.predictor = base == "full";
  s.map_rule = map_rule;
  s.what = std::string(base == "baseline" ? "learned navigator, no graph" : base == "obs_graph" ? "learned navigator, observed graph" : "learned navigator, observed graph + CGGN") +
           (star ? ", true types" : ", noisy-oracle types");
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int experiment_area_goal_rooms(const ExperimentArgs& a) {
  if (a.train.empty() || a.eval.empty()) throw sim::Error("experiment area-goal-rooms", "--train and --eval are required");
  if (a.max_steps < 1) throw sim::Error("--max-steps", "must be at least 1");
  const std::vector<std::string> order = a.rows.empty() ? area_goal_room_rows() : a.rows;  // names checked by the parser
  if (std::set<std::string>(order.begin(), order.end()).size() != order.size()) throw sim::Error("--rows", "a row is named twice");
  const bool trains = std::any_of(order.begin(), order.end(), [&](const std::string& r) { return row_spec(r, a.map_rule).kind == RowSpec::kLearned; });
  if (trains && a.epochs + a.improve < 1) throw sim::Error("--epochs", "0 imitation epochs need --improve");
  using toponav::OutputEntry;
  static const toponav::OutputLayout layout{
      {"table.json"}, {"table.md"},
      OutputEntry::folder_of("models", {OutputEntry::file("*.tnw", toponav::OutputKind::kWeights),
                                        OutputEntry::file("*.png", toponav::OutputKind::kPng)})};
  const fs::path out = toponav::check_output_folder(a.out, layout, a.force);
  const auto t_all = std::chrono::steady_clock::now();
  const std::vector<engine::PredictorGraph> train = engine::load_predictor_graphs(a.train);
  const std::vector<engine::PredictorGraph> eval = engine::load_predictor_graphs(a.eval);
  const std::vector<engine::RoomEpisode> episodes = engine::room_episodes(eval);
  if (episodes.empty()) throw sim::Error(a.eval, "no room episode (every room graph has a single room type)");
  if (engine::room_episodes(train).empty()) throw sim::Error(a.train, "no room episode to train on (every room graph has a single room type)");
  models::set_num_threads(a.threads);
  toponav::StagingDir staging(out);
  fs::create_directories(staging.path() / "models");

  // G: the CGGN, trained on --train unless given (or no row needs it).
  std::shared_ptr<const engine::Predictor> predictor;
  std::string predictor_source;
  const bool needs_g = std::any_of(order.begin(), order.end(), [&](const std::string& r) { return row_spec(r, a.map_rule).predictor; });
  if (!a.predictor.empty()) {  // read even when no row uses it: a wrong file fails now, as eval's --predictor
    auto given = engine::load_cggn_predictor(a.predictor);
    if (needs_g) predictor = std::move(given), predictor_source = fs::absolute(a.predictor).string();
  } else if (needs_g) {
    engine::PredictorTraining opt;
    opt.seed = a.seed;
    opt.iterations = a.predictor_iterations;
    opt.samples.nearest_share = 0.5;  // half the samples go to the nearest room of the goal's type, as an agent does
    engine::PredictorTrainLog log;
    const auto t0 = std::chrono::steady_clock::now();
    auto net = std::make_shared<const models::Cggn>(engine::train_predictor(train, {}, models::CggnConfig{}, opt, &log));
    net->save(staging.path() / "models" / "predictor.tnw");
    predictor = engine::make_cggn_predictor(net, "trained on --train, " + std::to_string(opt.iterations) + " iterations");
    predictor_source = "models/predictor.tnw";
    if (!a.quiet) std::fprintf(stderr, "area-goal-rooms: CGGN %d iterations on %zu train graphs, %.0f s\n", opt.iterations, train.size(), seconds_since(t0));
  }
  const auto prior = std::make_shared<const engine::TypePrior>(engine::count_type_prior(train));

  // Every row trains (when learned) and runs on its own thread: rows share nothing but the
  // read-only graphs, prior and CGGN, and each is seeded alone, so the table is the same for any
  // thread count.
  struct RowResult {
    engine::RoomScores scores;
    std::vector<float> curve;
    engine::RoomImproveLog improve;
    std::optional<models::NavigatorNet> net;
    double train_s = 0.0;
  };
  std::vector<RowResult> results(order.size());
  models::parallel_for(static_cast<int>(order.size()), [&](int i) {
    const std::string& row = order[static_cast<size_t>(i)];
    RowResult& r = results[static_cast<size_t>(i)];
    const RowSpec spec = row_spec(row, a.map_rule);
    engine::RoomRunConfig rc;
    rc.max_steps = a.max_steps;
    rc.perfect = spec.perfect;
    rc.map_rule = spec.map_rule;
    rc.predictor = spec.predictor ? predictor.get() : nullptr;
    rc.seed = a.seed;
    std::unique_ptr<engine::RoomPolicy> policy;
    if (spec.kind == RowSpec::kRandom) policy = engine::make_random_room_policy(a.seed);
    else if (spec.kind == RowSpec::kRule) policy = engine::make_prior_room_policy(prior);
    else {
      engine::RoomTraining opt;
      opt.seed = a.seed;
      opt.epochs = a.epochs;
      opt.improve_epochs = a.improve;
      opt.episodes_per_epoch = a.train_episodes;
      opt.improve_lr = a.improve_lr;
      opt.improve_temperature = a.improve_temperature;
      if (a.residual) opt.residual_on = prior;
      const auto t0 = std::chrono::steady_clock::now();
      r.net.emplace(engine::train_room_navigator(
          train, spec.graph, rc, opt, &r.curve,
          [&](int epoch, float value) {
            if (a.quiet) return;
            if (epoch < opt.epochs)
              std::fprintf(stderr, "area-goal-rooms: %s epoch %d/%d loss %.3f (%.0f s)\n", row.c_str(), epoch + 1, opt.epochs, value, seconds_since(t0));
            else  // r.improve holds this epoch's figures already
              std::fprintf(stderr, "area-goal-rooms: %s improvement epoch %d/%d, greedy SR on --train %.1f, greedy or one step off it %.1f (%.0f s)\n",
                           row.c_str(), epoch - opt.epochs + 1, opt.improve_epochs, value, r.improve.best_sr.back(), seconds_since(t0));
          },
          &r.improve));
      r.train_s = seconds_since(t0);
      policy = std::make_unique<engine::LearnedRoomPolicy>(*r.net, false, prior);
    }
    std::vector<engine::RoomRun> runs;
    for (const engine::RoomEpisode& e : episodes) runs.push_back(engine::run_room_episode(eval[static_cast<size_t>(e.graph)], e, *policy, rc));
    r.scores = engine::score_room_runs(runs);
    if (!a.quiet) std::fprintf(stderr, "area-goal-rooms: %-14s SR %5.1f  SPL %5.1f  (%d episodes)\n", row.c_str(), r.scores.sr, r.scores.spl, r.scores.episodes);
  });

  nlohmann::json rows = nlohmann::json::object(), notes = nlohmann::json::object();
  std::ostringstream md;
  md << "| row | what | episodes | SR | SPL | training s |\n|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < order.size(); ++i) {
    const std::string& row = order[i];
    const RowSpec spec = row_spec(row, a.map_rule);
    const RowResult& r = results[i];
    if (r.net) {
      r.net->save(staging.path() / "models" / (row + ".tnw"));
      if (!r.curve.empty())
        ui::write_png_atomically(ui::draw_loss_curve({}, r.curve, "navigator " + row + " (student forcing), loss per epoch"),
                                 staging.path() / "models" / (row + "_loss.png"));
      if (!r.improve.greedy_sr.empty())
        ui::write_png_atomically(ui::draw_loss_curve({}, r.improve.greedy_sr, "navigator " + row + " (rollout improvement), greedy SR % on --train per epoch"),
                                 staging.path() / "models" / (row + "_improve.png"));
    }
    const engine::RoomScores& s = r.scores;
    rows[row] = {{"episodes", s.episodes}, {"sr", s.sr}, {"spl", s.spl}};
    notes[row] = spec.what + (spec.kind == RowSpec::kLearned && a.residual ? ", residual on rule_dfs_prior" : "") +
                 (spec.kind == RowSpec::kLearned && a.improve > 0 ? ", rollout improvement " + std::to_string(a.improve) + " epochs" : "") +
                 (spec.map_rule ? ", M" : "") + (spec.predictor ? ", G = CGGN" : "");
    char line[384];
    std::snprintf(line, sizeof line, "| `%s` | %s | %d | %.1f | %.1f | %.0f |\n", row.c_str(), notes[row].get<std::string>().c_str(), s.episodes, s.sr, s.spl, r.train_s);
    md << line;
  }
  nlohmann::json j = {{"experiment", "area-goal-rooms"}, {"train", fs::absolute(a.train).string()},
                      {"eval", fs::absolute(a.eval).string()}, {"seed", a.seed}, {"max_steps", a.max_steps},
                      {"rows", rows}, {"order", order}, {"rows_what", notes},
                      {"predictor", predictor_source}, {"map_rule", a.map_rule}, {"residual", a.residual},
                      {"epochs", a.epochs}, {"improve_epochs", a.improve}, {"train_episodes", a.train_episodes},
                      {"note", "unstarred learned rows perceive room types through the noisy oracle (graph-only buildings); starred rows and rule_dfs_prior see true types; SR and SPL in percent, SPL on room hops"},
                      {"seconds", seconds_since(t_all)}};
  sim::write_json_atomically(staging.path() / "table.json", j);
  {
    std::ofstream f(staging.path() / "table.md");
    f << "# Area-Goal on room graphs (`toponav experiment area-goal-rooms`, seed " << a.seed << ", " << a.max_steps
      << " room steps)\n\n" << md.str();
    if (!f) throw sim::Error((staging.path() / "table.md").string(), "cannot write");
  }
  staging.commit();
  std::printf("%s", md.str().c_str());
  return 0;
}

}  // namespace toponav::app
