// toponav: one executable, subcommands wired to app/commands.h. CLI11 is included only here.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/atomic_file.h"
#include "core/output_path.h"
#include "core/interrupt.h"
#include "models/allocator.h"

using namespace toponav::app;

namespace {

/// What main prints of an error: the outputs a staging folder stood for instead of the folder,
/// and control characters (a newline in a file name or a value) escaped, so the error stays one
/// line whatever the user gave.
std::string error_line(const std::string& what) {
  std::string out;
  for (const char c : toponav::with_final_paths(what)) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

/// A seed: decimal digits only, at most 2^64 - 1 (CLI11 read "-1" as 2^64 - 1 and "" as 0).
CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        const bool digits = !v.empty() && v.size() <= 20 && v.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || (v.size() == 20 && v > "18446744073709551615"))
          return "'" + v + "' is not a seed (a whole number 0 .. 18446744073709551615)";
        return {};
      },
      "SEED");
}

/// A value that must not be empty when the option is given ('' used to mean "not given").
CLI::Validator non_empty() {
  return CLI::Validator([](std::string& v) -> std::string { return v.empty() ? "is empty" : ""; }, "");
}

/// Every whole-number option reads decimal digits only. CLI11 converts with base 0, so "0x10"
/// read as 16 and "010" as 8 (octal: `--seed 010` ran seed 8); an empty value read "Value  not in
/// range". Added to every option whose type is INT or UINT, in front of its own checks: the value
/// is refused unless it is an optional sign and digits, and leading zeros are dropped ("010" is 10).
void decimal_integers(CLI::App& app) {
  for (CLI::Option* o : app.get_options({})) {
    const std::string type = o->get_type_name();
    const std::string base = type.substr(0, type.find(':'));
    if (base != "INT" && base != "UINT") continue;
    o->transform(CLI::Validator(
        [](std::string& v) -> std::string {
          if (v.empty()) return "is empty (give it a value, or leave it out for its default)";
          const size_t sign = v[0] == '-' || v[0] == '+' ? 1 : 0;
          if (v.size() == sign || v.find_first_not_of("0123456789", sign) != std::string::npos)
            return "'" + v + "' is not a whole number in decimal digits";
          const size_t first = std::min(v.find_first_not_of('0', sign), v.size() - 1);
          v = v.substr(0, sign) + v.substr(first);
          return {};
        },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands({})) decimal_integers(*sub);
}

/// --force of the subcommands whose --out is a folder ("Outputs are the user's", DESIGN.md).
void add_force_flag(CLI::App* sub, bool& force) {
  sub->add_flag("--force", force, "write --out even when it holds files toponav did not write (they may be replaced or deleted)");
}

/// A finite number in [lo, hi]: CLI11's Range lets a NaN through (every comparison with it is
/// false), and a NaN learning rate trains weights that are all NaN.
CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
          return "'" + s + "' is not a finite number in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]";
        return {};
      },
      "FINITE in [" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]");
}

/// Options of a subcommand that only some of its variants (its positional `what`: `train
/// perception`, `experiment ablation`) read. CLI11 declares one option set per subcommand, so
/// `train markov --lr 0.1` and `experiment ablation --max-steps 3` were accepted and ignored; an
/// option given to a variant that does not read it is a usage error now.
struct VariantOptions {
  CLI::App* cli = nullptr;
  std::function<std::string()> variant;  //!< the variant the parse chose ("navigator --level room": a variant of one)
  std::vector<std::pair<std::string, std::vector<std::string>>> only;  //!< option → the variants that read it
};
std::vector<VariantOptions>& variant_options() {
  static std::vector<VariantOptions> v;
  return v;
}
/// Registers, for subcommand `cli` whose chosen variant `variant()` names after the parse: each
/// group's options are read by the group's variants only ("navigator" covers "navigator --level
/// room"). Options not named are read by every variant.
void only_for(CLI::App* cli, std::function<std::string()> variant,
              const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>>& groups) {
  VariantOptions v{cli, std::move(variant), {}};
  for (const auto& [variants, options] : groups)
    for (const std::string& o : options) {
      cli->get_option(o);  // throws at start-up for a name that is not an option: a typo here fails every run
      v.only.emplace_back(o, variants);
    }
  variant_options().push_back(std::move(v));
}
/// "train markov: --lr is an option of train perception only", or "" when every option given is read.
std::string misused_variant_option() {
  for (const VariantOptions& v : variant_options()) {
    if (!*v.cli) continue;
    const std::string chosen = v.variant();
    for (const auto& [name, variants] : v.only) {
      const bool reads = std::any_of(variants.begin(), variants.end(),
                                     [&](const std::string& r) { return chosen == r || chosen.rfind(r + " ", 0) == 0; });
      if (v.cli->get_option(name)->count() == 0 || reads) continue;
      std::string list;
      for (size_t i = 0; i < variants.size(); ++i)
        list += (i == 0 ? "" : i + 1 == variants.size() ? " and " : ", ") + variants[i];
      return v.cli->get_name() + " " + chosen + ": " + name + " is an option of " + v.cli->get_name() + " " + list +
             " only";
    }
  }
  return "";
}

/// A subcommand: the CLI11 node its flags hang on and what runs it.
struct Subcommand {
  CLI::App* cli = nullptr;
  std::function<int()> run;
};
using SubcommandTable = std::vector<Subcommand>;

/// Registers `run` for subcommand `cli`; its arguments are owned by the table entry and returned
/// for the flags to fill.
template <class Args>
Args& command(SubcommandTable& table, CLI::App* cli, std::function<int(const Args&)> run) {
  auto args = std::make_shared<Args>();
  table.push_back({cli, [args, run] { return run(*args); }});
  return *args;
}

/// The world: generating, importing, inspecting and rendering buildings.
void add_world_commands(CLI::App& app, SubcommandTable& table) {
  auto* g = app.add_subcommand("gen", "generate procedural buildings: DIR/<building_id>/ per building");
  GenArgs& gen = command<GenArgs>(table, g, cmd_gen);
  g->add_option("--split", gen.split, "train | val | test")->check(CLI::IsMember({"train", "val", "test"}));
  g->add_option("--count", gen.count, "number of buildings (default: 61 train / 11 val / 18 test)")
      ->check(CLI::Range(0, 100000));
  g->add_option("--seed", gen.seed, "generation seed")->check(seed_value());
  g->add_option("--out", gen.out, "output folder (holds building folders only)")->required();
  g->add_flag("--quiet", gen.quiet, "no progress output");
  add_force_flag(g, gen.force);

  auto* im = app.add_subcommand("import-mp3d", "import real MP3D navigation graphs and region labels");
  ImportMp3dArgs& imp = command<ImportMp3dArgs>(table, im, cmd_import_mp3d);
  im->add_option("--connectivity", imp.connectivity, "folder of <scan>_connectivity.json")->required();
  im->add_option("--labels", imp.labels, "vp2room_label.json")->required();
  im->add_option("--scans", imp.scans, "file with one scan id per line (default: every scan in --labels)");
  im->add_option("--out", imp.out, "output folder: one <scan>/ per scan")->required();
  add_force_flag(im, imp.force);

  auto* ims = app.add_subcommand("import-mesh", "import a user's own building mesh with a regions file");
  ImportMeshArgs& imesh = command<ImportMeshArgs>(table, ims, cmd_import_mesh);
  ims->add_option("mesh", imesh.mesh, "MESH (glTF, OBJ, PLY, FBX, IFC, ... anything assimp reads)")->required();
  ims->add_option("--regions", imesh.regions, "REGIONS.json")->required();
  ims->add_option("--out", imesh.out, "BUILDING_DIR to write")->required();
  add_force_flag(ims, imesh.force);

  auto* fca = app.add_subcommand("furniture-cache",
                                 "decimate the furniture catalogue's models into the shared cache (gen does it on first use)");
  FurnitureCacheArgs& fc = command<FurnitureCacheArgs>(table, fca, cmd_furniture_cache);
  fca->add_option("--catalogue", fc.catalogue, "folder of .sh3f catalogues (default: /usr/share/sweethome3d/furniture)");
  fca->add_option("--out", fc.out, "cache root (default: $TOPONAV_FURNITURE_CACHE or ~/.cache/toponav/furniture)");
  fca->add_flag("--force", fc.force, "rebuild even when up to date, and write into a --out holding other files");

  auto* in = app.add_subcommand("info", "summarise a building directory");
  InfoArgs& info = command<InfoArgs>(table, in, cmd_info);
  in->add_option("building", info.building, "BUILDING_DIR")->required();
  in->add_flag("--json", info.json, "machine-readable output");
  in->add_flag("--viewpoints", info.viewpoints, "also list every viewpoint: id (for pano --viewpoint), region, type, floor, position");

  auto* pa = app.add_subcommand("pano", "render an equirectangular panorama");
  PanoArgs& pano = command<PanoArgs>(table, pa, cmd_pano);
  pa->add_option("building", pano.building, "BUILDING_DIR")->required();
  pa->add_option("--viewpoint", pano.viewpoint, "viewpoint id (image_id)")->required();
  pa->add_option("--heading", pano.heading_deg, "heading of the centre column, degrees clockwise from +y");
  pa->add_option("--elevation", pano.elevation_deg, "elevation, degrees (up positive)");
  pa->add_option("--size", pano.size, "WIDTHxHEIGHT, e.g. 512x256");
  pa->add_option("--kind", pano.kind, "rgb | depth | region | object")
      ->check(CLI::IsMember({"rgb", "depth", "region", "object"}));
  pa->add_option("--out", pano.out, "output PNG")->required();

  auto* ma = app.add_subcommand("map", "draw the top-down map of a building");
  MapArgs& map = command<MapArgs>(table, ma, cmd_map);
  ma->add_option("building", map.building, "BUILDING_DIR")->required();
  ma->add_option("--out", map.out, "output PNG")->required();
  ma->add_option("--floor", map.floor, "one floor only (default: all floors side by side)");
  ma->add_option("--trace", map.trace, "draw this trace's path, the shortest path and the goal rooms (a trace of this building)");

  auto* ec = app.add_subcommand("eval-colour",
                                "nearest-mean-colour room classifier: how much a panorama's mean colour gives its room type away");
  EvalColourArgs& ecol = command<EvalColourArgs>(table, ec, cmd_eval_colour);
  ec->add_option("--train", ecol.train, "folder of training building folders")->required();
  ec->add_option("--test", ecol.test, "folder of test building folders")->required();
  ec->add_option("--size", ecol.size, "panorama WIDTHxHEIGHT (default 128x64)");
  ec->add_option("--out", ecol.out, "write per-class figures as JSON");
  ec->add_flag("--quiet", ecol.quiet, "no progress");

  auto* st = app.add_subcommand("stats", "layout statistics of a building set, generated vs real");
  StatsArgs& stats = command<StatsArgs>(table, st, cmd_stats);
  st->add_option("--buildings", stats.buildings, "folder of building folders")->required();
  st->add_option("--reference", stats.reference,
                 "MP3D folder (connectivity/, vp2room_label.trainval.json, scenes_train.txt); "
                 "default: $TOPONAV_MP3D, else ../shared/mp3d beside the source tree (MP3D data is never shipped)");
  st->add_option("--save-reference", stats.save_reference, "write the reference statistics as JSON");
  st->add_option("--json", stats.json_out, "also write the comparison as JSON");
  st->add_flag("--verbose", stats.verbose, "a line per building (and per MP3D scan) as it is read");

}

/// Episodes, evaluation runs and their comparison.
void add_run_commands(CLI::App& app, SubcommandTable& table) {
  auto* ep = app.add_subcommand("episodes", "make navigation episodes on a building set");
  EpisodesArgs& eps = command<EpisodesArgs>(table, ep, cmd_episodes);
  ep->add_option("--buildings", eps.buildings, "folder of building folders");
  ep->add_option("--task", eps.task, "area | object")->check(CLI::IsMember({"area", "object"}));
  ep->add_option("--count", eps.count, "number of episodes (at most 1,000,000: each holds a few KB while the file is written)")->check(CLI::Range(1, 1000000));
  ep->add_option("--seed", eps.seed, "seed")->check(seed_value());
  ep->add_option("--out", eps.out, "episodes.json");
  ep->add_option("--evaluate-parser", eps.evaluate_parser,
                 "score the instruction parser on a REVERIE file and exit (needs --labels)");
  ep->add_option("--labels", eps.labels, "vp2room_label.json giving the true goal rooms");

  auto* e = app.add_subcommand("eval", "run an agent on episodes and score it");
  EvalArgs& ev = command<EvalArgs>(table, e, cmd_eval);
  e->add_option("--buildings", ev.buildings, "folder of building folders")->required();
  e->add_option("--episodes", ev.episodes, "episodes.json (ours, R2R- or REVERIE-style)")->required();
  e->add_option("--agent", ev.agent, "random | baseline | G | G,P | G,M | G,P,M (slots: G subgoals, P perception rule, M map rule); "
                "a star = that slot from ground truth (G*, P*: oracles), P~ = the noisy-oracle perception (G,P~,M); "
                "the experiments' @50 rows are --max-steps 50");
  e->add_option("--max-steps", ev.max_steps, "steps per episode (15 or 50 in the paper)")->check(CLI::Range(1, 100000));
  e->add_option("--top-k", ev.top_k, "k of the P rule")->check(CLI::Range(1, 1000));
  e->add_option("--view-evidence", ev.view_evidence,
                "learned perception: weight of the views towards a viewpoint in its camera's room type (0 = the panorama alone; default 0.75)")
      ->check(finite_in(0.0, 10.0));  // engine::kMaxViewEvidence
  e->add_option("--seed", ev.seed, "seed of the random agent and the noisy oracles")->check(seed_value());
  e->add_option("--threads", ev.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 256));
  e->add_option("--predictor", ev.predictor, "G: CGGN weights (default resources/models/predictor.tnw), 'markov' for the type-Markov stand-in, or a type-Markov table FILE.json (train markov)");
  e->add_option("--navigator", ev.navigator, "navigator weights (train navigator), or 'heuristic' (default)");
  e->add_option("--out", ev.out, "results directory")->required();
  e->add_flag("--quiet", ev.quiet, "no progress bar");
  e->add_option("--shard", ev.shard,
                "I/N: run only the I-th (from 0) of N contiguous blocks of the entries; `toponav merge` joins the N folders")
      ->check(non_empty());
  e->add_option("--cache-mb", ev.cache_mb,
                "MB the learned perception may keep of its networks' outputs (emptied and refilled when full; results do not change)")
      ->check(CLI::Range(1, 1 << 20));
  e->add_flag("--resume", ev.resume,
              "--out holds this very run, stopped by Ctrl-C: keep its finished entries and run the rest");
  add_force_flag(e, ev.force);

  auto* mg = app.add_subcommand("merge", "join the shards of one eval run (--shard I/N) into exactly the folder the whole run writes");
  MergeArgs& mga = command<MergeArgs>(table, mg, cmd_merge);
  mg->add_option("shards", mga.shards, "the N results folders, in any order")->required();
  mg->add_option("--out", mga.out, "results directory")->required();
  add_force_flag(mg, mga.force);

  auto* di = app.add_subcommand("diff", "episodes whose outcome differs between two results directories");
  DiffArgs& df = command<DiffArgs>(table, di, cmd_diff);
  di->add_option("results_a", df.a, "RESULTS_A")->required();
  di->add_option("results_b", df.b, "RESULTS_B")->required();
  di->add_flag("--other-episodes", df.other_episodes,
               "pair entries by instr_id although the two runs read different episodes files (e.g. one a subset of the other): an instr_id must name the same episode in both");

  auto* ex = app.add_subcommand("experiment", "the paper's experiments as one command each: ablation (DIR/table.json, table.md, runs/, stop_confusion/), area-goal-rooms (DIR/table.json, table.md, models/)");
  ExperimentArgs& xa = command<ExperimentArgs>(table, ex, cmd_experiment);
  ex->add_option("what", xa.what, "ablation | area-goal-rooms")->required()->check(CLI::IsMember({"ablation", "area-goal-rooms"}));
  ex->add_option("--buildings", xa.buildings, "ablation: folder of building folders");
  ex->add_option("--episodes", xa.episodes, "ablation: episodes file");
  ex->add_option("--train", xa.train, "area-goal-rooms: buildings to train on (room graphs)");
  ex->add_option("--eval", xa.eval, "area-goal-rooms: buildings to evaluate on (room graphs)");
  ex->add_option("--max-steps", xa.max_steps, "area-goal-rooms: room steps (default 15)")->check(CLI::Range(1, 1000));
  ex->add_option("--epochs", xa.epochs, "area-goal-rooms: navigator imitation epochs (default 4; 0 needs --improve)")->check(CLI::Range(0, 1000));
  ex->add_option("--improve", xa.improve, "area-goal-rooms: rollout policy-improvement epochs after the imitation (default 0)")->check(CLI::Range(0, 1000));
  ex->add_option("--improve-lr", xa.improve_lr, "area-goal-rooms: their learning rate (default 1e-4)")->check(finite_in(1e-7, 1.0));
  ex->add_option("--improve-temperature", xa.improve_temperature, "area-goal-rooms: tau of their targets softmax(return / tau) (default 0.1)")->check(finite_in(1e-4, 100.0));
  ex->add_option("--train-episodes", xa.train_episodes, "area-goal-rooms: training episodes per epoch (default 0 = all; else a random subset each epoch)")->check(CLI::Range(0, 100000000));
  ex->add_option("--rows", xa.rows, "area-goal-rooms: comma-separated rows to run (default all)")
      ->delimiter(',')
      ->check(CLI::IsMember(area_goal_room_rows()));
  ex->add_option("--predictor-iterations", xa.predictor_iterations, "area-goal-rooms: CGGN steps when --predictor is not given (default 2000)")->check(CLI::Range(1, 1000000));
  ex->add_flag("--map-rule", xa.map_rule, "area-goal-rooms: the learned rows also apply M");
  ex->add_flag("--residual", xa.residual,
               "area-goal-rooms: each learned row's net corrects rule_dfs_prior's scores (logits = a * rule + net)");
  ex->add_option("--navigator", xa.navigator, "ablation: navigator weights for every row, '' for the shipped pair, or 'heuristic' (default)");
  ex->add_option("--predictor", xa.predictor, "G for every row: ablation as eval (weights, markov or a FILE.json table); area-goal-rooms: CGGN weights instead of training one");
  ex->add_option("--seed", xa.seed, "seed")->check(seed_value());
  ex->add_option("--threads", xa.threads, "threads (0 = all cores)")->check(CLI::Range(0, 64));
  ex->add_option("--out", xa.out, "DIR")->required();
  ex->add_flag("--force", xa.force, "replace --out even when it holds files toponav did not write");
  ex->add_flag("--quiet", xa.quiet, "no progress");
  only_for(ex, [&xa] { return xa.what; },
           {{{"ablation"}, {"--buildings", "--episodes", "--navigator"}},
            {{"area-goal-rooms"},
             {"--train", "--eval", "--max-steps", "--rows", "--epochs", "--improve", "--improve-lr", "--improve-temperature",
              "--train-episodes", "--residual", "--map-rule", "--predictor-iterations"}}});
  // steps of a CGGN that is trained only when --predictor does not name one
  ex->get_option("--predictor-iterations")->excludes(ex->get_option("--predictor"));

  auto* pa = app.add_subcommand("parse", "the goal an instruction names (room code and object class) as JSON");
  ParseArgs& pr = command<ParseArgs>(table, pa, cmd_parse);
  pa->add_option("instruction", pr.instruction, "INSTRUCTION (quote it)")->required();

}

/// Training and evaluating the learned models (and the room level of runs).
void add_model_commands(CLI::App& app, SubcommandTable& table, const std::string& command_line) {
  auto* t = app.add_subcommand("train", "build or train a model: markov (the type-Markov predictor table), perception (the room classifier), localizer (the same-room MLP), view (the view model of candidates), predictor (the CGGN graph predictor), navigator (the learned navigator)");
  TrainArgs& tr = command<TrainArgs>(table, t, cmd_train);
  t->add_option("what", tr.what, "markov | perception | localizer | view | predictor | navigator")->required()->check(CLI::IsMember({"markov", "perception", "localizer", "view", "predictor", "navigator"}));
  t->add_option("--buildings", tr.buildings, "train buildings")->required();
  t->add_option("--out", tr.out, "output file")->required();
  t->add_option("--seed", tr.seed, "seed")->check(seed_value());
  {  // perception (the room classifier); docs/perception.md
    auto& tp = tr.perception;
    t->add_option("--epochs", tp.epochs, "perception, view, navigator: epochs (default 14, view 30, navigator 4)")->check(CLI::Range(1, std::numeric_limits<int>::max()))->each([&tp](const std::string&) { tp.epochs_given = true; });
    t->add_option("--size", tp.size, "perception: input WIDTHxHEIGHT dividing --render-size (default 128x64)");
    t->add_option("--render-size", tp.render_size,
                  "perception: panoramas rendered at WIDTHxHEIGHT, then box-filtered to --size; every user of the weights renders so "
                  "(default 512x256)");
    t->add_option("--loss", tp.loss, "perception: focal (gamma 0.5) | ce")->check(CLI::IsMember({"focal", "ce"}));
    t->add_option("--gamma", tp.gamma, "perception: focal loss gamma")->check(finite_in(0.0, 10.0));
    t->add_option("--width", tp.width, "perception: channels per conv stage (default 16,32,64,128)");
    t->add_option("--stem-stride", tp.stem_stride, "perception: stride of the first conv (default 1)")->check(CLI::Range(1, 4));
    t->add_option("--batch", tp.batch, "perception: batch size")->check(CLI::Range(2, 1024));
    t->add_option("--lr", tp.lr, "perception: Adam step size (cosine decay)")->check(finite_in(1e-8, 1.0));
    t->add_option("--class-weight-power", tp.class_weight_power, "perception: class weight = (mean/count)^power")
        ->check(finite_in(0.0, 4.0));
    t->add_option("--classes", tp.classes, "perception: region codes kept (default: the shipped list)");
    t->add_option("--curve", tp.curve, "perception: loss-curve PNG (default: WEIGHTS with .loss.png)");
    t->add_option("--eval-buildings", tp.eval_buildings, "perception: score on these buildings after training");
    t->add_option("--report", tp.report, "perception: JSON with settings, times and scores");
    t->add_option("--cache", tp.cache, "perception, localizer, view: folder caching rendered panorama sets");
    t->add_option("--threads", tp.threads, "perception, view, predictor, navigator: threads for rendering, training and rollouts")->check(CLI::Range(1, 64));
    t->add_flag("--quiet", tp.quiet, "perception, localizer, view, predictor, navigator: no progress");
  }

  t->add_option("--pose", tr.pose, "localizer: pose input none | raw | fourier (default fourier, L = 5)")
      ->check(CLI::IsMember({"none", "raw", "fourier"}));
  t->add_option("--classifier", tr.classifier, "localizer, view: room classifier weights (default: resources/models/room_classifier.tnw)");
  t->add_option("--calibrate", tr.calibrate,
                "view: buildings held out from --buildings; the softmax temperature is fit on their views (lowest NLL) and stored");
  t->add_option("--temperature", tr.view_temperature,
                "view: store this softmax temperature (> 1 softens the views; the shipped file: 3, chosen in the loop on val, docs/perception.md)")
      ->check(finite_in(0.01, 100.0));
  t->add_flag("--fine", tr.view_fine, "view: rows also pool the room classifier's map of the stage before the last (twice the columns)");
  t->add_option("--target", tr.view_target,
                "view: own = train on the candidate's room type (default), cone = on the room types its view cone shows (the oracles' cone)")
      ->check(CLI::IsMember({"own", "cone"}));
  t->add_option("--appearance", tr.appearance,
                "localizer: on = the net also compares the cameras' floor and wall colours (default), off = features and pose only")
      ->check(CLI::IsMember({"on", "off"}));
  t->add_flag("--variants", tr.variants, "localizer: also train the other two pose variants next to --out (<stem>.<pose>.tnw)");

  {  // navigator; docs/navigation.md
    auto& tn = tr.navigator;
    t->add_option("--agent", tn.agent, "navigator: the variant's SPEC (G: graph + CGGN; no G: the Baseline; P*: perfect types; P, M: rule layers)");
    t->add_flag("--residual", tn.residual,
                "navigator: the net learns a correction to a rule's scores (logits = a * rule + net; untrained, it scores as the "
                "rule): the heuristic at viewpoint level, rule_dfs_prior's type prior (counted on --buildings) at room level");
    t->add_option("--level", tn.level, "navigator: viewpoint (default) | room")->check(CLI::IsMember({"viewpoint", "room"}));
    t->add_option("--count", tn.count, "navigator, viewpoint level: area episodes generated on --buildings (default 1000)")->check(CLI::Range(1, 1000000));
    t->add_option("--max-steps", tn.max_steps, "navigator: steps per training episode (default 15)")->check(CLI::Range(1, 1000));
    t->add_option("--predictor", tn.predictor, "navigator: G as eval's --predictor (weights, markov or a FILE.json table; default resources/models/predictor.tnw)");
  }
  {  // predictor (the CGGN); docs/prediction.md
    auto& tp = tr.predictor;
    t->add_option("--val", tp.val, "predictor: validation buildings (validation loss on the curve)");
    t->add_option("--iterations", tp.iterations, "predictor: Adam steps of 60 samples (default 5000)")->check(CLI::Range(1, 1000000));
    t->add_option("--hidden", tp.hidden, "predictor: node state size")->check(CLI::Range(1, 4096));
    t->add_option("--layers", tp.layers, "predictor: rounds of message passing (R)")->check(CLI::Range(1, 64));
    t->add_option("--mixtures", tp.mixtures, "predictor: Bernoulli mixture components (K)")->check(CLI::Range(1, 256));
    t->add_option("--nodes", tp.nodes, "predictor: rooms generated per step (B, default 5)")->check(CLI::Range(1, 64));
    t->add_option("--nearest-share", tp.nearest_share, "predictor: share of samples on a shortest path to the start's nearest room of the end's type")->check(finite_in(0.0, 1.0));
    t->add_option("--shortest-share", tp.shortest_share, "predictor: share of samples on a shortest path instead of a uniform simple one")->check(finite_in(0.0, 1.0));
    t->add_option("--weight-decay", tp.weight_decay, "predictor: decoupled weight decay per unit step (AdamW; default 0: plain Adam, the paper's)")->check(finite_in(0.0, 0.5));
    t->add_option("--lr-final", tp.lr_final, "predictor: last step size as a share of the first, by a cosine (default 1: constant, the paper's)")->check(finite_in(1e-6, 1.0));
    t->add_option("--soft-share", tp.soft_share, "predictor: share of samples with noisy room distributions (default 0.5)")->check(finite_in(0.0, 1.0));
    t->add_option("--init", tp.init, "predictor: start from these CGGN weights (their size, R, K and B) instead of a random net, e.g. to fine-tune the shipped net on other buildings");
  }
  // audited against what each variant's code reads (app/cmd_train*.cpp and the rest)
  only_for(t, [&tr] { return tr.what == "navigator" ? "navigator --level " + tr.navigator.level : tr.what; },
           {{{"perception", "localizer", "view", "predictor", "navigator"}, {"--seed"}},
            {{"perception", "view", "navigator"}, {"--epochs"}},
            {{"perception"},
             {"--size", "--render-size", "--loss", "--gamma", "--width", "--stem-stride", "--batch", "--lr",
              "--class-weight-power", "--classes", "--curve", "--eval-buildings", "--report"}},
            {{"perception", "localizer", "view"}, {"--cache"}},
            {{"perception", "view", "predictor", "navigator"}, {"--threads"}},
            {{"perception", "localizer", "view", "predictor", "navigator"}, {"--quiet"}},
            {{"localizer"}, {"--pose", "--appearance", "--variants"}},
            {{"localizer", "view"}, {"--classifier"}},
            {{"view"}, {"--calibrate", "--temperature", "--fine", "--target"}},
            {{"navigator"}, {"--agent", "--level", "--residual", "--max-steps", "--predictor"}},
            {{"navigator --level viewpoint"}, {"--count"}},
            {{"predictor"},
             {"--val", "--iterations", "--hidden", "--layers", "--mixtures", "--nodes", "--nearest-share",
              "--shortest-share", "--soft-share", "--weight-decay", "--lr-final", "--init"}}});

  auto* epr = app.add_subcommand("eval-predictor", "graph prediction scores of the CGGN and the type-Markov chain on the same samples");
  EvalPredictorArgs& evr = command<EvalPredictorArgs>(table, epr, cmd_eval_predictor);
  epr->add_option("--buildings", evr.buildings, "folder of building folders (generated or import-mp3d)")->required();
  epr->add_option("--weights", evr.weights, "CGGN weights (default: resources/models/predictor.tnw)");
  epr->add_option("--markov", evr.markov, "type-Markov table of the baseline (default: resources/type_markov.json)");
  epr->add_option("--nodes", evr.nodes, "rooms generated (B; the weights' own)")->check(CLI::Range(1, 64));
  epr->add_option("--samples", evr.samples, "samples")->check(CLI::Range(1, 10000000));
  epr->add_option("--seed", evr.seed, "sample seed")->check(seed_value());
  epr->add_option("--threads", evr.threads, "threads (0 = the models' default)")->check(CLI::Range(0, 64));
  epr->add_option("--out", evr.out, "FILE.json")->required();

  auto* ep2 = app.add_subcommand("eval-perception", "score the room classifier on a building set (class-averaged top-1/top-5)");
  EvalPerceptionArgs& evp = command<EvalPerceptionArgs>(table, ep2, cmd_eval_perception);
  ep2->add_option("--buildings", evp.buildings, "folder of building folders")->required();
  ep2->add_option("--weights", evp.weights, "folder with room_classifier.tnw, or the file (default: resources/models)");
  ep2->add_option("--out", evp.out, "metrics.json (pictures beside it)")->required();
  ep2->add_option("--cache", evp.cache, "folder caching rendered panorama sets");
  ep2->add_option("--threads", evp.threads, "threads")->check(CLI::Range(1, 64));
  ep2->add_flag("--quiet", evp.quiet, "no progress");

  auto* elc = app.add_subcommand("eval-localizer", "same-room accuracy on balanced pairs (same floor, within 10 m) of test buildings");
  EvalLocalizerArgs& el = command<EvalLocalizerArgs>(table, elc, [command_line](const EvalLocalizerArgs& a) {
    EvalLocalizerArgs with_line = a;
    with_line.command_line = command_line;
    return cmd_eval_localizer(with_line);
  });
  elc->add_option("--buildings", el.buildings, "test buildings")->required();
  elc->add_option("--weights", el.weights, "same-room weight files (default: resources/models/same_room.tnw)");
  elc->add_option("--classifier", el.classifier, "room classifier weights (default: resources/models/room_classifier.tnw)");
  elc->add_option("--seed", el.seed, "pair sampling seed")->check(seed_value());
  elc->add_option("--cache", el.cache, "folder caching rendered panorama sets (as eval-perception's)");
  elc->add_option("--out", el.out, "metrics JSON (same_room_accuracy = the first weights')")->required();
  elc->add_option("--append-md", el.append_md, "append a results table to this markdown file (docs/results.md)");

  auto* emc = app.add_subcommand("eval-mapping", "room level of eval runs: rooms created vs visited, purity, fused type accuracy");
  EvalMappingArgs& em = command<EvalMappingArgs>(table, emc, [command_line](const EvalMappingArgs& a) {
    EvalMappingArgs with_line = a;
    with_line.command_line = command_line;
    return cmd_eval_mapping(with_line);
  });
  emc->add_option("--results", em.results, "eval results directories")->required();
  emc->add_option("--buildings", em.buildings, "replaces the traces' buildings root");
  emc->add_option("--out", em.out, "metrics JSON")->required();
  emc->add_option("--append-md", em.append_md, "append the table to this markdown file (docs/results.md)");

}

/// The debugger: headless frames and videos, the window, and the README's demo.
void add_debugger_commands(CLI::App& app, SubcommandTable& table) {
  auto* rd = app.add_subcommand("render", "render the debugger's frames headlessly (PNG per step, MP4)");
  RenderArgs& rend = command<RenderArgs>(table, rd, cmd_render);
  rd->add_option("--trace", rend.trace, "a trace file");
  rd->add_option("--results", rend.results,
                 "an eval results directory: one video per matching episode; twice (A, B) with --episode: both runs side by side");
  rd->add_option("--episode", rend.episode, "with --results: only this episode (instr_id, e.g. 34_0), as frames (--out) and --video");
  rd->add_option("--override", rend.override_at,
                 "with --trace: K:VIEWPOINT or K:STOP (K 0-based; a candidate id or its first characters) — the recorded run to "
                 "step K, the forced action, the agent onward, beside the recording");
  rd->add_option("--filter", rend.filter, "with --results: only episodes with this tag");
  rd->add_option("--shard", rend.shard,
                 "with --results: I/N, only the I-th (from 0) of N contiguous blocks of the episodes picked (one --out per shard)")
      ->check(non_empty());
  rd->add_option("--buildings", rend.buildings, "replaces the trace's buildings root");
  rd->add_option("--step", rend.step, "render only step K")->check(CLI::Range(0, std::numeric_limits<int>::max()));
  rd->add_option("--out", rend.out, "frames folder (--trace) or videos folder (--results)")->required();
  rd->add_option("--video", rend.video, "--trace: also write this H.264 MP4")->check(non_empty());
  rd->add_option("--tween", rend.tween,
                 "videos: N frames per step, the N-1 in-between ones seen along the hop (played N times faster)");
  add_force_flag(rd, rend.force);

  auto* ex = app.add_subcommand("export", "one step's scene graph, imagined rooms included, as JSON or Graphviz DOT");
  ExportArgs& exp = command<ExportArgs>(table, ex, cmd_export);
  ex->add_option("--trace", exp.trace, "a trace file (eval's RESULTS_DIR/traces/ID.json)")->required();
  ex->add_option("--step", exp.step, "the step, 0-based")->required()->check(CLI::Range(0, std::numeric_limits<int>::max()));
  ex->add_option("--format", exp.format, "json | dot (render DOT with Graphviz: dot -Tpng)")
      ->check(CLI::IsMember({"json", "dot"}))
      ->capture_default_str();
  ex->add_option("--out", exp.out, "output file (default: standard output)");

  auto* pl = app.add_subcommand("plot", "charts of one or two eval runs: SR and SPL by goal type, path length, floors; failure tags");
  PlotArgs& plot = command<PlotArgs>(table, pl, cmd_plot);
  pl->add_option("--results", plot.results, "a results directory; twice to compare run A with run B")->required();
  pl->add_option("--buildings", plot.buildings, "replaces the traces' buildings root (charts by floors)");
  pl->add_option("--out", plot.out, "folder of PNG charts")->required();
  add_force_flag(pl, plot.force);

  auto* gu = app.add_subcommand("gui", "the debugger in a window");
  GuiArgs& gui = command<GuiArgs>(table, gu, cmd_gui);
  gu->add_option("--buildings", gui.buildings, "folder of building folders (live mode, with --episodes)");
  gu->add_option("--episodes", gui.episodes, "episodes file (live mode)");
  gu->add_option("--trace", gui.trace, "replay a trace");
  gu->add_option("--results", gui.results,
                 "browse an eval results directory; given twice (A, then B), both runs side by side with the "
                 "episodes whose outcome flips listed first")
      ->allow_extra_args(false);
  gu->add_option("--screenshot", gui.screenshot, "debug: after --frames frames write the window to this PNG and exit");
  gu->add_option("--frames", gui.frames, "debug: frames to draw before --screenshot")->check(CLI::Range(1, std::numeric_limits<int>::max()));

  auto* de = app.add_subcommand("demo", "the README's main job: default buildings, panoramas and a map");
  DemoArgs& demo = command<DemoArgs>(table, de, cmd_demo);
  de->add_option("--out", demo.out, "output folder");
  add_force_flag(de, demo.force);

}

}  // namespace

/// The first option or positional of the parsed (sub)commands given as an empty string (''): CLI11
/// reads '' as "not given" for text and as 0 for numbers, so `--heading ''` ran at 0° and
/// `--episode ''` rendered every episode. `--navigator ''` keeps its documented meaning (the
/// shipped learned pair).
std::string empty_value(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_name() == "--navigator") continue;
    for (const std::string& r : o->results())
      if (r.empty()) return o->get_name();
  }
  for (const CLI::App* sub : app.get_subcommands())
    if (std::string e = empty_value(*sub); !e.empty()) return e;
  return "";
}

/// A command's exit status once what it printed has reached standard output: a full disk or a
/// closed pipe there is an error like any other (`toponav parse … > /dev/full` exited 0 with its
/// output lost).
int flush_standard_output(int rc) {
  std::cout.flush();
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int err = errno;
  if (flushed && !std::ferror(stdout) && std::cout.good()) return rc;
  std::fprintf(stderr, "toponav: standard output: %s\n", err != 0 ? std::strerror(err) : "cannot write what the command printed (is the disk full?)");
  return rc != 0 ? rc : 1;
}

int main(int argc, char** argv) {
  toponav::models::keep_freed_memory();  // before any thread: training is 4-5x faster (models/allocator.h)
  toponav::install_interrupt_handlers();  // Ctrl-C: long commands stop between episodes/frames, writing nothing
  if (argc >= 2 && std::string(argv[1]) == "bench") {
#ifdef TOPONAV_HAVE_BENCH
    return flush_standard_output(cmd_bench(argc - 1, argv + 1));
#else
    std::fprintf(stderr, "toponav: bench: this build has no benchmarks (configured with TOPONAV_BUILD_BENCHMARKS=OFF)\n");
    return 2;
#endif
  }

  CLI::App app{"toponav: a visual debugger for topological-map navigation agents"};
  app.require_subcommand(1);
  // every subcommand's --help shows each option's default ("[15]"), and REQUIRED where there is none
  app.option_defaults()->always_capture_default();
  std::string command_line = "toponav";  // recorded by the evaluations that write markdown
  for (int i = 1; i < argc; ++i) command_line += " " + std::string(argv[i]);
  SubcommandTable table;
  add_world_commands(app, table);
  add_run_commands(app, table);
  add_model_commands(app, table, command_line);
  add_debugger_commands(app, table);
  app.add_subcommand("bench", "run the benchmarks (Google Benchmark flags pass through)");
  decimal_integers(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help
    // a bad flag is one line, as every other error (CLI11's own adds a second: "Run with --help …")
    std::fprintf(stderr, "toponav: %s (--help lists the options)\n", error_line(e.what()).c_str());
    return 2;  // a usage error, whichever of CLI11's codes (101 ..) it carries (docs/reliability.md)
  }
  if (const std::string misused = misused_variant_option(); !misused.empty()) {
    std::fprintf(stderr, "toponav: %s (--help lists the options)\n", error_line(misused).c_str());
    return 2;
  }
  if (const std::string empty = empty_value(app); !empty.empty()) {
    std::fprintf(stderr, "toponav: %s: is empty (give it a value, or leave it out for its default)\n", error_line(empty).c_str());
    return 2;
  }
  try {
    const toponav::OutputClaims claims;  // no command reads what it is about to replace
    for (const Subcommand& c : table)
      if (*c.cli) return flush_standard_output(c.run());
  } catch (const toponav::Interrupted& e) {
    std::fprintf(stderr, "toponav: %s\n", error_line(e.what()).c_str());
    return 130;
  } catch (const std::filesystem::filesystem_error& e) {  // "PATH: problem", as every other error
    const std::string where = e.path1().empty() ? std::string("filesystem") : e.path1().string();
    std::fprintf(stderr, "toponav: %s\n", error_line(where + ": " + e.code().message()).c_str());
    return 1;
  } catch (const std::bad_alloc&) {  // "std::bad_alloc" says nothing a user can act on
    std::fprintf(stderr, "toponav: out of memory: the command needs more than this machine gives it (a size option such as --hidden, --size or --count may be too large)\n");
    return 1;
  } catch (const std::exception& e) {  // an error inside a staging folder names the output it stood for
    std::fprintf(stderr, "toponav: %s\n", error_line(e.what()).c_str());
    return 1;
  }
  return 0;
}
