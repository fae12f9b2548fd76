// toponav demo: the README's main job on the embedded default world (for now: buildings,
// panoramas and a map; the episode debugger replaces it when the engine lands).
#include <cstdio>
#include <filesystem>
#include <map>

#include "app/commands.h"
#include "app/image_output.h"
#include "sim/building_io.h"
#include "sim/panorama_renderer.h"
#include "sim/region_codes.h"
#include "ui/top_down_map.h"

namespace toponav::app {
namespace fs = std::filesystem;

namespace {

bool has_buildings(const fs::path& dir) {
  if (!fs::is_directory(dir)) return false;
  for (const auto& e : fs::directory_iterator(dir))
    if (fs::exists(e.path() / "connectivity.json")) return true;
  return false;
}

}  // namespace

int cmd_demo(const DemoArgs& a) {
  const fs::path root = a.out;
  const fs::path buildings = root / "buildings";
  for (const char* split : {"train", "val", "test"}) {
    if (has_buildings(buildings / split)) continue;
    GenArgs g;
    g.split = split;
    g.seed = 0;
    g.out = (buildings / split).string();
    cmd_gen(g);
  }
  // The first test building in id order: deterministic whatever the file system lists first.
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(buildings / "test"))
    if (e.is_directory() && e.path().filename().string()[0] != '.') dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  if (dirs.empty()) throw sim::Error((buildings / "test").string(), "no buildings");
  const sim::Building b = sim::load_building(dirs.front());
  const fs::path out = root / "demo" / b.id;

  const ui::TopDownMap map = ui::draw_top_down_map(b);
  write_png_atomically(map.image, out / "map.png");
  std::printf("map        %s\n", (out / "map.png").c_str());

  // One panorama per room type: the viewpoint nearest the centre of the first room of each type.
  const sim::PanoramaRenderer renderer(b);
  std::map<char, int> chosen;
  for (const sim::Region& r : b.regions) {
    if (chosen.count(r.code)) continue;
    int best = -1;
    double best_d = 1e30;
    for (int i = 0; i < b.nav.size(); ++i) {
      const auto& v = b.nav.viewpoints[i];
      const double d = (v.position - r.box.center()).head<2>().norm();
      if (v.region_index == r.index && d < best_d) best = i, best_d = d;
    }
    if (best >= 0) chosen[r.code] = best;
  }
  for (const auto& [code, vi] : chosen) {
    const auto& v = b.nav.viewpoints[vi];
    const sim::RenderOutput pano = renderer.render_panorama(v.position.cast<float>(), 0.0, 1024, 512);
    std::string name(sim::region_code_name(code));
    std::replace(name.begin(), name.end(), ' ', '_');
    const fs::path file = out / ("pano_" + name + ".png");
    write_png_atomically(rgb_image(pano), file);
    std::printf("panorama   %s  (%s, viewpoint %s)\n", file.c_str(), name.c_str(), v.id.c_str());
  }
  std::printf("buildings  %s/{train,val,test}\n", buildings.c_str());
  return 0;
}

}  // namespace toponav::app
