// toponav train: models built from train buildings: the type-Markov predictor table (the
// labelled stand-in for the learned graph predictor), and dispatch to perception, localizer, view, predictor.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/output_path.h"
#include "engine/type_markov.h"
#include "models/weights_io.h"
#include "sim/building_io.h"
#include "sim/error.h"

namespace toponav::app {
namespace fs = std::filesystem;

namespace {

/// toponav replaces only what it wrote: an existing --out must be one of its files of that kind
/// (a weight file by its magic; the type-Markov table by its "format"), else nothing is trained.
void check_replaceable(const TrainArgs& a) {
  std::error_code ec;
  if (!fs::exists(a.out, ec)) return;
  std::ifstream f(a.out, std::ios::binary);
  bool ours = false;
  if (a.what == "markov") {
    const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
    ours = j.is_object() && j.value("format", "") == "toponav-type-markov";
  } else {
    char magic[8] = {};
    ours = f.read(magic, sizeof magic) && std::memcmp(magic, models::kWeightMagic, sizeof magic) == 0;
  }
  if (!ours)
    throw sim::Error(a.out, std::string("exists and is not a toponav ") + (a.what == "markov" ? "type-Markov table" : "weight file") +
                                "; toponav replaces only its own files: choose another --out");
}

}  // namespace

int cmd_train(const TrainArgs& a) {
  toponav::check_output_file(a.out, a.what == "markov" ? toponav::OutputKind::kJson : toponav::OutputKind::kWeights);
  check_replaceable(a);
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
