// toponav train: models built from train buildings: the type-Markov predictor table (the
// labelled stand-in for the learned graph predictor), and dispatch to perception, localizer, view, predictor.
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "core/output_path.h"
#include "engine/type_markov.h"
#include "sim/building_io.h"
#include "sim/error.h"

namespace toponav::app {
namespace fs = std::filesystem;

int cmd_train(const TrainArgs& a) {
  toponav::check_output_file(a.out);
  if (a.what == "localizer") return cmd_train_localizer(a);
  if (a.what == "perception") return cmd_train_perception(a);
  if (a.what == "view") return cmd_train_view(a);
  if (a.what == "predictor") return cmd_train_predictor(a);
  if (a.what == "navigator") return cmd_train_navigator(a);
  if (a.what != "markov") throw sim::Error("train", "unknown model '" + a.what + "'");
  const std::vector<fs::path> dirs = sim::list_building_folders(a.buildings);
  engine::TypeMarkovTable t;
  for (const fs::path& d : dirs) t.add(sim::load_nav_graph(d, d.filename().string()));
  t.source = "room graphs of " + std::to_string(dirs.size()) + " buildings in " + fs::path(a.buildings).filename().string() +
             " (shortest room-graph paths to the nearest room of each type)";
  engine::save_type_markov(t, a.out);
  std::fprintf(stderr, "train markov: %d buildings -> %s\n", t.buildings, a.out.c_str());
  return 0;
}

}  // namespace toponav::app
