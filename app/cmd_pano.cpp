// toponav pano: render one panorama of a building viewpoint to a PNG.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/commands.h"
#include "app/resources.h"
#include "app/size_option.h"
#include "core/output_path.h"
#include "ui/image_output.h"
#include "sim/bounds.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/render/panorama_renderer.h"

namespace toponav::app {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr int kMaxSide = 16384;  // px, as PanoramaRenderer accepts


}  // namespace

int cmd_pano(const PanoArgs& a) {
  toponav::check_output_file(a.out, toponav::OutputKind::kPng);
  int width = 0, height = 0;
  std::tie(width, height) = parse_size_option(a.size, "--size", kMaxSide);
  auto shown = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  if (!std::isfinite(a.heading_deg) || std::abs(a.heading_deg) > sim::kMaxAngle)
    throw sim::Error("--heading", "not a finite angle in degrees (|value| <= 1e6): " + shown(a.heading_deg));
  if (!std::isfinite(a.elevation_deg) || std::abs(a.elevation_deg) > 90.0)
    throw sim::Error("--elevation", "not an angle in [-90, 90] degrees: " + shown(a.elevation_deg));
  if (a.kind != "rgb" && a.kind != "depth" && a.kind != "region" && a.kind != "object")
    throw sim::Error("--kind", "expected rgb, depth, region or object, got '" + a.kind + "'");

  const sim::Building b = sim::load_building(a.building, true, furniture_textures());
  const auto vp = b.nav.find(a.viewpoint);
  if (!vp) throw sim::Error(a.building, "viewpoint '" + a.viewpoint + "' not found");
  if (!b.has_geometry()) throw sim::Error(a.building, "no mesh: graph-only building");

  const sim::PanoramaRenderer renderer(b);
  const sim::RenderOutput r =
      renderer.render_panorama(b.nav.viewpoints[*vp].position.cast<float>(), a.heading_deg * kDegToRad,
                               width, height, a.elevation_deg * kDegToRad);
  cv::Mat image;
  if (a.kind == "rgb") image = ui::rgb_image(r);
  else if (a.kind == "depth") image = ui::depth_image(r);
  else if (a.kind == "region") image = ui::id_image(r.region, r.width, r.height);
  else image = ui::id_image(r.object, r.width, r.height);
  ui::write_png_atomically(image, a.out);
  return 0;
}

}  // namespace toponav::app
