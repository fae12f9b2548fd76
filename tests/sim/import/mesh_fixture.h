#pragma once
// What the import-mesh tests build their meshes and regions files from (test_mesh_import*.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/building.h"
#include "sim/import/mesh_export.h"

namespace toponav::test::mesh {

using sim::Box;
using sim::MeshPart;
using sim::Viewpoint;
namespace fs = std::filesystem;
using nlohmann::json;

inline Box box(double x0, double y0, double z0, double x1, double y1, double z1) {
  Box b;
  b.min = {x0, y0, z0};
  b.max = {x1, y1, z1};
  return b;
}

inline MeshPart part(const std::string& name, const std::vector<Box>& boxes, const std::string& material,
                      Eigen::Vector3f colour, int parent = -1) {
  MeshPart p;
  p.name = name;
  p.parent = parent;
  const int m = p.mesh.material(material, colour);
  for (const Box& b : boxes) p.mesh.add_box(b, -1, -1, m);
  return p;
}

/// A region of the house in world coordinates, written for a file whose up axis is `up`.
inline json box_region(const std::string& name, const std::string& code, const Box& w, char up) {
  if (up == 'z') return {{"name", name}, {"code", code}, {"min", {w.min.x(), w.min.y(), w.min.z()}},
                         {"max", {w.max.x(), w.max.y(), w.max.z()}}};
  // file (x, y, z) = world (x, z, -y)
  return {{"name", name}, {"code", code}, {"min", {w.min.x(), w.min.z(), -w.max.y()}},
          {"max", {w.max.x(), w.max.z(), -w.min.y()}}};
}

/// A fresh folder per test and name: ctest runs tests in parallel processes, each writing its own.
inline fs::path scratch(const std::string& name) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "mesh_import" / test / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

inline void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

inline double floor_z(const Viewpoint& v) { return v.position.z() - v.height; }

}  // namespace toponav::test::mesh
