#pragma once
/// @file
/// @brief Writing a scene of named parts (a node per part) through assimp's exporters, in a
/// chosen up axis: how tests and docs make the kind of file a user would import.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/building.h"

namespace toponav::sim {

/// @brief One node of an exported scene.
struct MeshPart {
  std::string name;                                  //!< node name; also its meshes' names (OBJ keeps only those)
  int parent = -1;                                   //!< index of the parent part (earlier in the list); -1 = root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  //!< node translation from its parent, world axes, m
  TriangleMesh mesh;                                 //!< geometry in the node's frame, world axes (z-up), m
};

/// @brief Writes `parts` to `file` with assimp's exporter `format_id` ("glb2", "obj", "ply", …),
/// expressed in a frame whose up axis is `up` ('y': file (x, y, z) = world (x, z, −y), the
/// inverse of import-mesh's conversion; 'z': world axes). One mesh per part and material.
/// @throws Error(file, problem) on a bad parent index or a failed export
void export_mesh_parts(const std::vector<MeshPart>& parts, const std::filesystem::path& file,
                       const std::string& format_id, char up);

}  // namespace toponav::sim
