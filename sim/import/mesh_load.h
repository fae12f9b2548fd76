#pragma once
/// @file
/// @brief Reading any assimp-readable mesh file into the world frame for import-mesh, keeping
/// what node names say about its geometry (door leaves, stairs). Assimp stays in the .cpp.
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "sim/building.h"

namespace toponav::sim {

/// @brief A mesh file in the world frame (z-up, m); regions and objects are not assigned yet.
struct LoadedMesh {
  TriangleMesh mesh;               //!< tri_region / tri_object -1; kTriPassable under door nodes
  std::vector<uint8_t> tri_stair;  //!< 1 for triangles under a stair node
  Box source_bounds;               //!< bounding box in the file's own frame (for messages)
};

/// @brief True when a node name marks a door: contains "door" in any case (IFC writes
/// "IfcDoor_…"), except inside "indoor" / "outdoor", which name places, not doors.
bool names_door(std::string_view name);
/// @brief True when a node name marks stairs: contains "stair" in any case.
bool names_stair(std::string_view name);

/// @brief Reads `file` with assimp (node transforms applied), converting its `up` axis ('y' or
/// 'z') to world z-up. Materials keep their name and diffuse colour; meshes with vertex colours
/// get one material per quantised colour. Geometry under a node whose name marks a door is
/// kTriPassable; under one that marks stairs, tri_stair (OBJ groups arrive as nodes).
/// @throws Error(file, problem) when assimp cannot read it or it holds no triangles
LoadedMesh load_mesh_file(const std::filesystem::path& file, char up);

}  // namespace toponav::sim
