// toponav eval-colour: the nearest-mean-colour room classifier (sim/colour_baseline.h), trained on
// the panoramas of one building set and scored on another. The appearance must keep it at or
// below 40 % class-averaged top-1 (issue 4), so colour alone does not give a room's type away.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/resources.h"
#include "app/size_option.h"
#include "core/output_path.h"
#include "sim/building_io.h"
#include "sim/render/colour_baseline.h"
#include "sim/error.h"
#include "sim/json_file.h"

namespace toponav::app {
namespace {

namespace fs = std::filesystem;

/// Mean-colour samples of every building with a mesh under `dir` (DIR/<building_id>/), sorted
/// by id so the figure does not depend on directory order.
std::vector<sim::ColourSample> samples_of(const std::string& dir, const sim::ColourSampleConfig& cfg,
                                          const char* what, bool quiet) {
  const std::vector<fs::path> buildings = sim::list_building_folders(dir);
  std::vector<sim::ColourSample> out;
  int done = 0;
  const auto textures = furniture_textures();
  for (const fs::path& p : buildings) {
    const sim::Building b = sim::load_building(p, true, textures);
    if (!b.has_geometry()) {
      std::fprintf(stderr, "toponav: warning: %s has no mesh; skipped\n", p.c_str());
      continue;
    }
    const auto s = sim::colour_samples(b, cfg);
    out.insert(out.end(), s.begin(), s.end());
    if (!quiet && ::isatty(2))
      std::fprintf(stderr, "\reval-colour: %s %d/%zu buildings", what, ++done, buildings.size());
  }
  if (!quiet && ::isatty(2)) std::fprintf(stderr, "\n");
  return out;
}

}  // namespace

int cmd_eval_colour(const EvalColourArgs& a) {
  if (!a.out.empty()) toponav::check_output_file(a.out, toponav::OutputKind::kJson);
  sim::ColourSampleConfig cfg;
  std::tie(cfg.width, cfg.height) = parse_size_option(a.size, "--size", 4096);

  sim::refuse_shared_buildings(sim::list_building_folders(a.train), "--train", sim::list_building_folders(a.test), "--test");
  const auto train = samples_of(a.train, cfg, "train", a.quiet);
  const auto test = samples_of(a.test, cfg, "test", a.quiet);
  const sim::ColourBaselineResult r = sim::colour_baseline(train, test);

  std::printf("nearest-mean-colour: class-averaged top-1 %.1f %%, top-1 %.1f %% (%d train, %d test panoramas; limit 40 %%)\n",
              r.class_avg_top1, r.top1, r.train_samples, r.test_samples);
  if (!a.out.empty()) {
    nlohmann::json per_class = nlohmann::json::object();
    for (const auto& [code, sc] : r.per_class)
      per_class[std::string(1, code)] = {{"train", sc.train}, {"test", sc.test}, {"correct", sc.correct},
                                         {"top1", sc.test ? 100.0 * sc.correct / sc.test : 0.0},
                                         {"mean_rgb", {sc.mean.x(), sc.mean.y(), sc.mean.z()}}};
    sim::write_json_atomically(a.out, {{"class_avg_top1", r.class_avg_top1}, {"top1", r.top1},
                           {"train_samples", r.train_samples}, {"test_samples", r.test_samples},
                           {"size", a.size}, {"per_class", per_class}},
                          2);
  }
  return 0;
}

}  // namespace toponav::app
