#pragma once
/// @file
/// @brief `import-mesh`: a user's own building mesh plus a REGIONS.json file → a Building with
/// viewpoints and navigability computed from the mesh (DESIGN.md Conventions, docs/import-mesh.md).
///
/// Errors are sim::Error naming the offending file, one line each. Nothing here writes files;
/// the caller writes the result with sim::write_building (atomic).
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sim/building.h"
#include "sim/navigability.h"

namespace toponav::sim {

inline constexpr int kRegionsFileVersion = 1;

/// @brief One region of REGIONS.json, converted to the world frame (z-up, metres).
///
/// A box region is stored as its four footprint corners, so boxes and polygons share one test.
struct RegionSpec {
  std::string name;
  char code = kOtherRoomCode;              //!< MP3D one-letter code
  bool is_box = false;                     //!< given as min/max (else as a polygon)
  std::vector<Eigen::Vector2d> footprint;  //!< world x, y; a simple polygon, either orientation
  double z0 = 0.0;                         //!< world z of its bottom (the floor), m
  double z1 = 0.0;                         //!< world z of its top (the ceiling), m

  /// @brief True when p lies inside the prism (borders included).
  bool contains(const Eigen::Vector3d& p) const;
  /// @brief True when (x, y) lies inside the footprint (borders included).
  bool contains_xy(const Eigen::Vector2d& q) const;
  /// @brief Footprint area × height, m³ (the "smallest wins" measure).
  double volume() const;
  /// @brief World-frame bounding box.
  Box bounds() const;
};

/// @brief REGIONS.json as read: the source frame's up axis and the regions in world frame.
struct RegionsFile {
  char up = 'z';                    //!< 'y' or 'z': the mesh file's up axis
  std::vector<RegionSpec> regions;  //!< in file order; region_index = position
};

/// @brief Reads and validates REGIONS.json (version, up, codes, boxes with min < max, simple
/// polygons of ≥ 3 points with floor < ceiling) and converts it to the world frame: for up = "y",
/// world (x, y, z) = (x, −z, y), as for glTF; a polygon's points are the two horizontal
/// coordinates, (x, z) for up = "y" and (x, y) for up = "z".
/// @throws Error(file, problem)
RegionsFile read_regions_file(const std::filesystem::path& file);

/// @brief Index of the smallest region (by volume) containing p, or -1; ties go to the first.
int region_at(const std::vector<RegionSpec>& regions, const Eigen::Vector3d& p);

/// @brief Converts a point of the mesh file's frame (up 'y' or 'z') to the world frame.
Eigen::Vector3d source_to_world(const Eigen::Vector3d& p, char up);

/// @brief Floor sampling and viewpoint placement parameters of import-mesh.
struct MeshImportConfig {
  NavConfig nav;                    //!< hop test, camera height (link_viewpoints uses it as is)
  double grid_spacing = 2.0;        //!< m between viewpoints in a room
  double stair_spacing = 1.0;       //!< m between viewpoints along stairs
  double lattice = 0.4;             //!< m, the floor probe lattice (viewpoints snap to it)
  double clearance = 0.3;           //!< m of free space around a viewpoint at body heights
  double headroom = 1.7;            //!< m of free space above a floor point
  double floor_band = 0.3;          //!< m above a room's floor level still counted as floor
  double min_floor_normal_z = 0.8;  //!< |n_z| of a walkable surface (about 37° of slope)
  double nudge = 0.05;              //!< m a triangle's centroid moves along its normal to pick its region
};

/// @brief What an import produced.
struct MeshImportResult {
  Building building;                  //!< ready for write_building
  std::vector<std::string> warnings;  //!< one line each: regions without floor, a disconnected graph
  int door_triangles = 0;             //!< triangles marked kTriPassable
  int stair_triangles = 0;            //!< triangles under `stair` nodes
  int components = 0;                 //!< connected components of the navigation graph
  Box source_bounds;                  //!< the mesh's bounding box in its own file's frame (for REGIONS.json)
};

/// @brief Receives one-line progress messages.
using MeshImportProgress = std::function<void(const std::string&)>;

/// @brief Imports `mesh_file` with `regions_file` as building `building_id`.
/// @throws Error naming the file: unreadable mesh or REGIONS.json, or no floor in any region
MeshImportResult import_mesh(const std::filesystem::path& mesh_file,
                             const std::filesystem::path& regions_file,
                             const std::string& building_id, const MeshImportConfig& cfg = {},
                             const MeshImportProgress& progress = {});

}  // namespace toponav::sim
