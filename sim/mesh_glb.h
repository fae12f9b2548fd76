#pragma once
/// @file
/// @brief A building's mesh as glTF binary (mesh.glb, through assimp, private to the .cpp).
#include <filesystem>

#include "sim/building.h"

namespace toponav::sim {

/// @brief Writes / reads the mesh as glTF binary (assimp). Region, object, material and flags
/// survive through mesh names "r<region>_o<object>_f<flags>" and material names.
void write_mesh_glb(const TriangleMesh& mesh, const std::filesystem::path& file);
TriangleMesh read_mesh_glb(const std::filesystem::path& file);

}  // namespace toponav::sim
