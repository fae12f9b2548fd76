#pragma once
/// @file
/// @brief A decimated furniture model as the furniture cache stores it, and its binary file format.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/building.h"

namespace toponav::sim {

/// @brief A catalogue model, decimated and normalised: width along x, depth along y with the
/// front facing +y, height along z, filling the unit box [-0.5, 0.5] × [-0.5, 0.5] × [0, 1].
/// An instance scales it to the catalogue size (width, depth, height), so the box of a placed
/// object is exactly the catalogue's.
struct FurnitureModel {
  std::string id;          //!< catalogue id, e.g. "Blend Swap CC-0#bed1"
  double width = 1.0;      //!< m, the catalogue's
  double depth = 1.0;      //!< m
  double height = 1.0;     //!< m
  double elevation = 0.0;  //!< m above the floor (wall-mounted pieces)
  std::vector<Material> materials;              //!< names as in the MTL; texture keys "furniture/<hash>.png"
  std::vector<Eigen::Vector3f> vertices;        //!< unit-box frame
  std::vector<Eigen::Vector2f> uvs;             //!< per vertex (OBJ convention, v up)
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<int> tri_material;                //!< index into materials
};

/// @brief The bytes of a model file. Layout (little-endian): "TNFM", u32 version (1), doubles
/// width, depth, height, elevation; u32 material count, then per material u32 name length +
/// bytes, f32 albedo r g b, u32 texture-key length + bytes; u32 vertex count, f32 x y z per
/// vertex, f32 u v per vertex; u32 triangle count, u32 i j k per triangle, u32 material per
/// triangle. The id is not stored (the cache's index.json names each file).
std::string encode_furniture_model(const FurnitureModel& m);

/// @brief Parses encode_furniture_model's bytes. @throws Error naming `where` when malformed
FurnitureModel decode_furniture_model(const std::string& bytes, const std::string& where);

}  // namespace toponav::sim
