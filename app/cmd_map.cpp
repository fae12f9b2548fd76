// toponav map: draw the top-down map of a building to a PNG.
#include <algorithm>
#include <string>

#include "app/commands.h"
#include "core/output_path.h"
#include "ui/image_output.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "ui/top_down_map.h"
#include "ui/trace_map.h"
#include "engine/trace.h"

namespace toponav::app {

int cmd_map(const MapArgs& a) {
  toponav::check_output_file(a.out, toponav::OutputKind::kPng);
  // The map needs regions, floors and the graph only; skipping the mesh keeps big buildings fast.
  const sim::Building b = sim::load_building(a.building, /*load_mesh=*/false);
  ui::TopDownMapConfig cfg;
  if (a.floor) {
    cfg.floor = *a.floor;
    const ui::FloorLevels lv = ui::floor_levels(b);
    if (std::find(lv.ids.begin(), lv.ids.end(), *a.floor) == lv.ids.end()) {
      std::string have;
      for (int id : lv.ids) have += (have.empty() ? "" : ", ") + std::to_string(id);
      std::string problem = "--floor ";
      problem += std::to_string(*a.floor) + ": no such floor (floors: " + have + ")";
      throw sim::Error(a.building, problem);
    }
  }
  if (a.trace.empty()) {
    ui::write_png_atomically(ui::draw_top_down_map(b, cfg).image, a.out);
    return 0;
  }
  const engine::Trace t = engine::load_trace(a.trace);
  engine::check_trace_of(t, b, a.trace);
  cv::Mat img;
  try {
    img = ui::draw_trace_map(b, t, cfg);
  } catch (const std::invalid_argument& e) {
    throw sim::Error(a.trace, e.what());
  }
  ui::write_png_atomically(img, a.out);
  return 0;
}

}  // namespace toponav::app
