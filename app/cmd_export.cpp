// toponav export: one step's scene graph (imagined rooms included) as JSON or Graphviz DOT.
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "app/commands.h"
#include "core/atomic_file.h"
#include "core/output_path.h"
#include "engine/scene_graph_export.h"
#include "engine/trace.h"
#include "sim/error.h"

namespace toponav::app {
namespace fs = std::filesystem;

int cmd_export(const ExportArgs& a) {
  if (!a.out.empty()) {
    std::error_code ec;
    if (fs::equivalent(a.out, a.trace, ec))
      throw sim::Error(a.out, "is also --trace, the trace this command reads; give the export another path");
    // a trace is toponav's own file, but not an export: replacing it would break the run it belongs to
    if (fs::is_regular_file(a.out, ec) && toponav::not_written_by_toponav(a.out, toponav::OutputKind::kTrace).empty())
      throw sim::Error(a.out, "exists and is an episode trace, which export does not replace; choose another path");
    toponav::check_output_file(a.out, a.format == "dot" ? toponav::OutputKind::kDot : toponav::OutputKind::kJson);
  }
  const engine::Trace t = engine::load_trace(a.trace);
  std::string text;
  try {
    text = a.format == "dot" ? engine::scene_graph_dot(t, a.step) : engine::scene_graph_json(t, a.step);
  } catch (const std::out_of_range& e) {
    throw sim::Error(a.trace, e.what());
  }
  if (a.out.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);  // main checks that it reached standard output
    return 0;
  }
  toponav::write_file_atomically(a.out, text);
  return 0;
}

}  // namespace toponav::app
