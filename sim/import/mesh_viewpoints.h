#pragma once
/// @file
/// @brief Where import-mesh puts viewpoints: floor found by downward rays on a lattice, kept
/// clear of walls and furniture, thinned to a grid per region (denser along stairs), then
/// bridged so that whatever the floor connects, the viewpoints connect too.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/building.h"
#include "sim/import/mesh_import.h"

namespace toponav::sim {

/// @brief A floor point a person can stand on (z = the surface), with its region.
struct FloorPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  //!< world, m; z is the floor or tread surface
  int region = -1;                              //!< smallest region holding it; -1 none (stairs only)
  bool stair = false;                           //!< on stair geometry or in a region of code 's'
};

/// @brief The outcome of viewpoint placement.
struct ViewpointPlacement {
  std::vector<FloorPoint> viewpoints;  //!< chosen floor points, sorted by region, height, x, y
  std::vector<double> region_floor;    //!< per region: its floor level, m; NaN when none found
  int candidates = 0;                  //!< floor points probed and kept before thinning
  int bridges = 0;                     //!< viewpoints added to join what the floor connects
  int pockets = 0;                     //!< floor points dropped as isolated pockets (insides of solids)
};

/// @brief Places viewpoints on `mesh` (kTriPassable triangles ignored) for `regions`.
/// @param tri_stair per triangle, 1 when it belongs to stair geometry
ViewpointPlacement place_viewpoints(const TriangleMesh& mesh, const std::vector<uint8_t>& tri_stair,
                                    const std::vector<RegionSpec>& regions,
                                    const MeshImportConfig& cfg);

}  // namespace toponav::sim
