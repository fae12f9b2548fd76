// toponav export: one step's scene graph (imagined rooms included) as JSON or Graphviz DOT.
#include <cstdio>
#include <stdexcept>

#include "app/commands.h"
#include "core/atomic_file.h"
#include "core/output_path.h"
#include "engine/scene_graph_export.h"
#include "engine/trace.h"
#include "sim/error.h"

namespace toponav::app {

int cmd_export(const ExportArgs& a) {
  if (!a.out.empty()) toponav::check_output_file(a.out, a.format == "dot" ? toponav::OutputKind::kDot : toponav::OutputKind::kJson);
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
