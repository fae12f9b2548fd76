// toponav stats: layout statistics of a building set, generated vs real (DESIGN.md room graph).
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/commands.h"
#include "app/resources.h"
#include "core/output_path.h"
#include "sim/error.h"
#include "sim/room_graph_stats.h"

namespace toponav::app {

namespace {

/// Per-building lines with --verbose; otherwise silent (the summary is the output).
sim::ProgressFn progress_for(bool verbose) {
  if (!verbose) return {};
  return [](const std::string& msg) { std::fprintf(stderr, "stats: %s\n", msg.c_str()); };
}

/// The real MP3D data is never in the repository: by default it is read where the project's
/// shared data lives (TOPONAV_MP3D, else ../shared/mp3d beside the source tree).
std::filesystem::path default_reference() {
  if (const char* env = std::getenv("TOPONAV_MP3D"); env && *env) return env;  // empty: unset, as every TOPONAV_ variable
  return (resources_dir() / ".." / ".." / "shared" / "mp3d").lexically_normal();
}

}  // namespace

int cmd_stats(const StatsArgs& a) {
  toponav::refuse_same_output({{"--save-reference", a.save_reference}, {"--json", a.json_out}});
  if (!a.save_reference.empty()) toponav::check_output_file(a.save_reference, toponav::OutputKind::kJson);
  if (!a.json_out.empty()) toponav::check_output_file(a.json_out, toponav::OutputKind::kJson);
  const sim::LayoutStats generated = sim::stats_of_buildings(a.buildings, progress_for(a.verbose));
  const std::filesystem::path mp3d = a.reference.empty() ? default_reference() : std::filesystem::path(a.reference);
  if (!std::filesystem::is_directory(mp3d))
    throw sim::Error(mp3d.string(), "no MP3D folder here (it is not shipped: give --reference MP3D_DIR or set TOPONAV_MP3D)");
  const sim::LayoutStats reference = sim::mp3d_reference_stats(mp3d, progress_for(a.verbose));
  if (!a.save_reference.empty()) {
    sim::save_layout_stats(reference, a.save_reference);
    std::fprintf(stderr, "stats: reference statistics written to %s\n", a.save_reference.c_str());
  }
  const sim::LayoutComparison comparison = sim::compare_layouts(generated, reference);
  std::fputs(sim::format_comparison(comparison).c_str(), stdout);
  if (!a.json_out.empty()) sim::save_comparison_json(comparison, a.json_out);
  return 0;
}

}  // namespace toponav::app
