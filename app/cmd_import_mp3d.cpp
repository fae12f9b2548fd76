// toponav import-mp3d: real MP3D navigation graphs and region labels → building folders.
#include <cstdio>

#include "app/commands.h"
#include "core/output_path.h"
#include "sim/building_io.h"
#include "sim/import/mp3d_import.h"

namespace toponav::app {

int cmd_import_mp3d(const ImportMp3dArgs& a) {
  sim::Mp3dImportConfig config;
  config.connectivity_dir = a.connectivity;
  config.labels_file = a.labels;
  config.scans_file = a.scans;
  config.out_dir = toponav::check_output_folder(a.out, {sim::kBuildingFolderEntry}, a.force);
  // before the first scan's progress line: an input inside the output it replaces is refused now,
  // not when its file is first read
  for (const std::string& in : {a.connectivity, a.labels, a.scans})
    if (!in.empty()) toponav::refuse_reading_an_output(in);
  const sim::Mp3dImportResult result = sim::import_mp3d(config, [](const std::string& msg) {
    std::fprintf(stderr, "import-mp3d: %s\n", msg.c_str());
  });
  for (const std::string& w : result.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::printf("imported %zu scans into %s\n", result.scans.size(), config.out_dir.c_str());
  return 0;
}

}  // namespace toponav::app
