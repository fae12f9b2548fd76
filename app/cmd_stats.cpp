// toponav stats: layout statistics of a building set, generated vs real (DESIGN.md room graph).
#include <cstdio>

#include "app/commands.h"
#include "app/resources.h"
#include "core/output_path.h"
#include "sim/room_graph_stats.h"

namespace toponav::app {

namespace {

/// Per-building lines with --verbose; otherwise silent (the summary is the output).
sim::ProgressFn progress_for(bool verbose) {
  if (!verbose) return {};
  return [](const std::string& msg) { std::fprintf(stderr, "stats: %s\n", msg.c_str()); };
}

/// The shipped summary of the real MP3D train scans (aggregate counts only).
std::filesystem::path shipped_reference() { return resources_dir() / "mp3d_train_room_stats.json"; }

}  // namespace

int cmd_stats(const StatsArgs& a) {
  if (!a.save_reference.empty()) toponav::check_output_file(a.save_reference);
  if (!a.json_out.empty()) toponav::check_output_file(a.json_out);
  const sim::LayoutStats generated = sim::stats_of_buildings(a.buildings, progress_for(a.verbose));
  const sim::LayoutStats reference = a.reference.empty()
                                         ? sim::load_layout_stats(shipped_reference())
                                         : sim::mp3d_reference_stats(a.reference, progress_for(a.verbose));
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
