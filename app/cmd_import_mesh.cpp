// toponav import-mesh: a user's own building mesh plus REGIONS.json → a building directory.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/import/mesh_import.h"

namespace toponav::app {
namespace fs = std::filesystem;

int cmd_import_mesh(const ImportMeshArgs& a) {
  // write_building replaces what is there: only a building directory toponav wrote, or --force.
  const fs::path out = toponav::check_output_folder(a.out, sim::kBuildingDirLayout, a.force);
  const std::string id = out.filename().string();  // the folder's name is the building id

  const bool tty = ::isatty(2);  // progress lines only on a terminal; logs get the summary
  const auto t0 = std::chrono::steady_clock::now();
  const sim::MeshImportResult r = sim::import_mesh(a.mesh, a.regions, id, {}, [&](const std::string& m) {
    if (tty) std::fprintf(stderr, "import-mesh: %s\n", m.c_str());
  });
  sim::write_building(r.building, out);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  for (const std::string& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  const sim::Building& b = r.building;
  int edges = 0;
  for (int i = 0; i < b.nav.size(); ++i)
    for (int j = i + 1; j < b.nav.size(); ++j) edges += b.nav.unobstructed[i][j];
  std::printf("imported %s: %d viewpoints, %d edges, %zu regions, %zu floors, %zu triangles "
              "(%d door, %d stair) in %.2f s\n",
              out.string().c_str(), b.nav.size(), edges, b.regions.size(), b.floors.size(),
              b.mesh->num_triangles(), r.door_triangles, r.stair_triangles, secs);
  const Eigen::Vector3d &lo = r.source_bounds.min, &hi = r.source_bounds.max;
  std::printf("mesh spans (%.2f, %.2f, %.2f) to (%.2f, %.2f, %.2f) in its own frame\n", lo.x(), lo.y(),
              lo.z(), hi.x(), hi.y(), hi.z());
  return 0;
}

}  // namespace toponav::app
