// import-mesh on a two-storey house the tests write with assimp (glTF y-up and OBJ z-up) — the
// spiral stairs are in test_mesh_import_stairs.cpp:
// ground floor living room and kitchen joined by a doorway with a closed door leaf, a dining
// nook inside the kitchen (overlapping regions), a straight stair up to one bedroom.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/import/mesh_export.h"
#include "sim/import/mesh_import.h"
#include "sim/import/mesh_load.h"
#include "sim/navigability.h"
#include "tests/sim/import/mesh_fixture.h"

using namespace toponav::sim;
using namespace toponav::test::mesh;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Regions of the house, in REGIONS.json order.
enum HouseRegion { kLiving, kKitchen, kNook, kBedroom, kStairs };

constexpr double kWallX = 6.0;                  // the ground-floor wall between living room and kitchen
constexpr double kDoorY0 = 2.0, kDoorY1 = 2.9;  // its doorway
constexpr int kTreads = 15;
constexpr double kRise = 3.0 / (kTreads + 1), kRun = 0.28;


/// The house in world coordinates (z-up, m); a 10 × 8 m footprint, storeys 3 m apart.
std::vector<MeshPart> house(const std::string& door_name = "Door_1") {
  std::vector<MeshPart> parts;
  parts.push_back(part("Building", {}, "none", {0.5f, 0.5f, 0.5f}));
  parts.push_back(part("Slabs",
                       {box(-0.1, -0.1, -0.2, 10.1, 8.1, 0.0),
                        // first floor, with the stairwell (x 1.0..5.2, y 0.1..1.2) left open
                        box(0.1, 0.1, 2.7, 1.0, 7.9, 3.0), box(5.2, 0.1, 2.7, 9.9, 7.9, 3.0),
                        box(1.0, 1.2, 2.7, 5.2, 7.9, 3.0), box(-0.1, -0.1, 5.7, 10.1, 8.1, 5.9)},
                       "floor_oak", {0.62f, 0.46f, 0.30f}, 0));
  parts.push_back(part("Walls",
                       {box(-0.1, -0.1, 0, 0.1, 8.1, 5.7), box(9.9, -0.1, 0, 10.1, 8.1, 5.7),
                        box(0.1, -0.1, 0, 9.9, 0.1, 5.7), box(0.1, 7.9, 0, 9.9, 8.1, 5.7),
                        // the ground-floor wall at x = 6 with its doorway
                        box(kWallX - 0.1, 0.1, 0, kWallX + 0.1, kDoorY0, 2.7),
                        box(kWallX - 0.1, kDoorY1, 0, kWallX + 0.1, 7.9, 2.7),
                        box(kWallX - 0.1, kDoorY0, 2.1, kWallX + 0.1, kDoorY1, 2.7),
                        // railing round the stairwell upstairs
                        box(1.0, 1.2, 3.0, 5.2, 1.25, 4.0), box(0.95, 0.1, 3.0, 1.0, 1.25, 4.0)},
                       "paint_cream", {0.90f, 0.84f, 0.70f}, 0));
  // a closed leaf filling the doorway
  parts.push_back(part(door_name, {box(kWallX - 0.03, kDoorY0, 0.0, kWallX + 0.03, kDoorY1, 2.08)},
                       "door_wood", {0.45f, 0.28f, 0.16f}, 0));
  // treads in the stair node's own frame; the node's offset places them (x 1.0..5.2, y 0.1..1.2)
  std::vector<Box> treads;
  for (int k = 1; k <= kTreads; ++k) treads.push_back(box((k - 1) * kRun, 0.0, 0.0, k * kRun, 1.1, k * kRise));
  MeshPart stair = part("Stair", treads, "stair_wood", {0.55f, 0.40f, 0.26f}, 0);
  stair.offset = {1.0, 0.1, 0.0};
  parts.push_back(stair);
  parts.push_back(part("Table", {box(2.5, 4.5, 0, 3.7, 5.5, 0.75)}, "obj_table", {0.3f, 0.5f, 0.7f}, 0));
  parts.push_back(part("Counter", {box(9.3, 0.1, 0, 9.9, 3.0, 0.9)}, "obj_counter", {0.8f, 0.8f, 0.8f}, 0));
  parts.push_back(part("Bed", {box(7.0, 5.5, 3.0, 9.0, 7.9, 3.55)}, "obj_bed", {0.7f, 0.3f, 0.3f}, 0));
  return parts;
}


json polygon_region(const std::string& name, const std::string& code,
                    const std::vector<Eigen::Vector2d>& pts, double floor, double ceiling, char up) {
  json poly = json::array();
  for (const auto& p : pts) poly.push_back({p.x(), up == 'z' ? p.y() : -p.y()});
  return {{"name", name}, {"code", code}, {"polygon", poly}, {"floor", floor}, {"ceiling", ceiling}};
}

/// REGIONS.json of the house: the kitchen as a polygon in glTF, the bedroom as one in OBJ; a
/// stairs region only when asked (else the stair is found by its node name alone).
json house_regions(char up, bool stairs_region) {
  json regions = json::array();
  regions.push_back(box_region("living room", "l", box(0.1, 0.1, 0, 5.9, 7.9, 2.7), up));
  if (up == 'y')
    regions.push_back(polygon_region("kitchen", "k", {{6.1, 0.1}, {9.9, 0.1}, {9.9, 7.9}, {6.1, 7.9}}, 0, 2.7, up));
  else
    regions.push_back(box_region("kitchen", "k", box(6.1, 0.1, 0, 9.9, 7.9, 2.7), up));
  regions.push_back(box_region("dining nook", "d", box(8.0, 5.0, 0, 9.9, 7.9, 2.7), up));
  if (up == 'z')
    regions.push_back(polygon_region("bedroom", "b", {{0.1, 0.1}, {9.9, 0.1}, {9.9, 7.9}, {0.1, 7.9}}, 3.0, 5.7, up));
  else
    regions.push_back(box_region("bedroom", "b", box(0.1, 0.1, 3.0, 9.9, 7.9, 5.7), up));
  if (stairs_region) regions.push_back(box_region("stairs", "s", box(1.0, 0.1, 0, 5.2, 1.2, 5.7), up));
  return {{"version", 1}, {"up", std::string(1, up)}, {"regions", regions}};
}


struct Fixture {
  fs::path mesh, regions;
};

Fixture write_house(const std::string& name, const std::string& format, char up, bool stairs_region,
                    const std::string& door_name = "Door_1") {
  const fs::path dir = scratch(name);
  Fixture f{dir / (format == "obj" ? "house.obj" : "house.glb"), dir / "regions.json"};
  export_mesh_parts(house(door_name), f.mesh, format == "obj" ? "obj" : "glb2", up);
  write_text(f.regions, house_regions(up, stairs_region).dump(1));
  return f;
}

const MeshImportResult& gltf_house() {
  static const MeshImportResult r = [] {
    const Fixture f = write_house("gltf", "glb", 'y', true);
    return import_mesh(f.mesh, f.regions, "house_gltf");
  }();
  return r;
}

const MeshImportResult& obj_house() {
  static const MeshImportResult r = [] {
    const Fixture f = write_house("obj", "obj", 'z', false);
    return import_mesh(f.mesh, f.regions, "house_obj");
  }();
  return r;
}


std::vector<int> in_region(const NavGraph& g, int region) {
  std::vector<int> out;
  for (int i = 0; i < g.size(); ++i)
    if (g.viewpoints[i].region_index == region) out.push_back(i);
  return out;
}

/// Checks shared by both fixtures: connected and symmetric, stairs link the floors, the closed
/// door passes, the wall beside it blocks.
void expect_house_graph(const MeshImportResult& r) {
  const Building& b = r.building;
  const NavGraph& g = b.nav;
  ASSERT_GT(g.size(), 10);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_TRUE(navigation_connected(g));
  EXPECT_EQ(r.components, 1);
  EXPECT_TRUE(every_region_has_viewpoint(b));
  for (int i = 0; i < g.size(); ++i) {
    EXPECT_EQ(g.viewpoints[i].id, viewpoint_id(b.id, i));
    for (int j = 0; j < g.size(); ++j) {
      EXPECT_EQ(g.unobstructed[i][j], g.unobstructed[j][i]);
      if (g.unobstructed[i][j]) {
        EXPECT_TRUE(g.visible[i][j]);
      }
    }
  }
  // Floors: on the ground (0), on the first floor (3) or on a tread in between, never on furniture.
  int treads = 0;
  for (const Viewpoint& v : g.viewpoints) {
    const double z = floor_z(v);
    const bool ground = std::abs(z) < 1e-3, first = std::abs(z - 3.0) < 1e-3;
    const bool stair = v.position.x() > 1.0 && v.position.x() < 5.2 && v.position.y() < 1.2;
    EXPECT_TRUE(ground || first || stair) << "viewpoint at floor height " << z;
    if (stair && !ground && !first) {
      ++treads;
      const double k = z / kRise;
      EXPECT_NEAR(k, std::round(k), 1e-3) << "not on a tread: " << z;
    }
    if (ground) {
      EXPECT_TRUE(v.region_code == 'l' || v.region_code == 'k' || v.region_code == 'd' || v.region_code == 's');
    }
    if (first) {
      EXPECT_TRUE(v.region_code == 'b' || v.region_code == 's');
    }
    // no viewpoint on or against the table, counter or bed (0.3 m clearance)
    EXPECT_FALSE(v.position.x() > 2.25 && v.position.x() < 3.95 && v.position.y() > 4.25 &&
                 v.position.y() < 5.75 && ground) << v.position.transpose();
  }
  EXPECT_GE(treads, 2) << "viewpoints along the flight";
  // Stairs link the floors: a path climbs through tread viewpoints (connectivity says the rest);
  // every hop rises at most max_rise.
  for (int i = 0; i < g.size(); ++i)
    for (int j : g.neighbours(i)) EXPECT_LE(std::abs(floor_z(g.viewpoints[i]) - floor_z(g.viewpoints[j])), 1.2 + 1e-6);

  // Living room ↔ kitchen side: edges cross the wall only through the doorway (the closed leaf
  // does not block), and some viewpoint pairs within reach across the wall stay unlinked.
  int through_door = 0, blocked_pairs = 0;
  for (int i = 0; i < g.size(); ++i)
    for (int j = 0; j < g.size(); ++j) {
      const Eigen::Vector3d a = g.viewpoints[i].position, c = g.viewpoints[j].position;
      if (!(a.x() < kWallX && c.x() > kWallX) || floor_z(g.viewpoints[i]) > 0.5 || floor_z(g.viewpoints[j]) > 0.5) continue;
      const double t = (kWallX - a.x()) / (c.x() - a.x());
      const double y = a.y() + t * (c.y() - a.y());
      if (g.unobstructed[i][j]) {
        ++through_door;
        EXPECT_GT(y, kDoorY0) << "edge through the wall at y = " << y;
        EXPECT_LT(y, kDoorY1) << "edge through the wall at y = " << y;
      } else if ((a - c).head<2>().norm() <= 3.0 && (y < kDoorY0 - 0.3 || y > kDoorY1 + 0.3)) {
        ++blocked_pairs;
      }
    }
  EXPECT_GE(through_door, 1) << "the closed door blocked the doorway";
  EXPECT_GE(blocked_pairs, 1) << "no viewpoint pair faces the wall: the wall test is vacuous";
}

}  // namespace

TEST(MeshImport, NodeNames) {
  EXPECT_TRUE(names_door("Door_1"));
  EXPECT_TRUE(names_door("IfcDoor_2O2Fr$t4X7Zf8NOew3FLOH"));
  EXPECT_TRUE(names_door("front DOOR leaf"));
  EXPECT_TRUE(names_door("Outdoor_terrace"));  // DESIGN: any name containing `door`, any case
  EXPECT_TRUE(names_door("outdoor_door"));
  EXPECT_FALSE(names_door("Window_3"));
  EXPECT_TRUE(names_stair("Stair"));
  EXPECT_TRUE(names_stair("IfcStairFlight_7"));
  EXPECT_TRUE(names_stair("STAIRCASE"));
  EXPECT_FALSE(names_stair("Table"));
}

TEST(MeshImport, SmallestRegionWinsAndPolygons) {
  RegionSpec big, small, ell;
  big.is_box = small.is_box = true;
  big.footprint = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  big.z0 = 0, big.z1 = 3;
  small.footprint = {{2, 2}, {4, 2}, {4, 4}, {2, 4}};
  small.z0 = 0, small.z1 = 3;
  // an L: the square (5..9)² without its top-right quarter (7..9)²
  ell.footprint = {{5, 5}, {9, 5}, {9, 7}, {7, 7}, {7, 9}, {5, 9}};
  ell.z0 = 0, ell.z1 = 3;
  const std::vector<RegionSpec> regions = {big, small, ell};
  EXPECT_EQ(region_at(regions, {3, 3, 1}), 1);
  EXPECT_EQ(region_at(regions, {1, 1, 1}), 0);
  EXPECT_EQ(region_at(regions, {6, 6, 1}), 2);
  EXPECT_EQ(region_at(regions, {8, 8, 1}), 0) << "the notch of the L is not in it";
  EXPECT_EQ(region_at(regions, {7, 8, 1}), 2) << "borders count";
  EXPECT_EQ(region_at(regions, {3, 3, 3.5}), -1);
  EXPECT_NEAR(ell.volume(), 12.0 * 3.0, 1e-9);
}

TEST(MeshImport, RegionsFileFrames) {
  const fs::path dir = scratch("frames");
  const fs::path f = dir / "regions.json";
  write_text(f, R"({"version": 1, "up": "y", "regions": [
    {"name": "a", "code": "k", "min": [1, 0, -5], "max": [4, 2.5, -2]},
    {"name": "b", "code": "b", "polygon": [[0, 0], [2, 0], [2, -3]], "floor": 3, "ceiling": 5.5}]})");
  const RegionsFile rf = read_regions_file(f);
  ASSERT_EQ(rf.regions.size(), 2u);
  EXPECT_EQ(rf.up, 'y');
  const Box a = rf.regions[0].bounds();  // world (x, -z, y)
  EXPECT_EQ(a.min, Eigen::Vector3d(1, 2, 0));
  EXPECT_EQ(a.max, Eigen::Vector3d(4, 5, 2.5));
  EXPECT_TRUE(rf.regions[1].contains({1.9, 2.5, 4}));   // file (x, z) = (1.9, -2.5)
  EXPECT_FALSE(rf.regions[1].contains({1.9, -2.5, 4}));
  EXPECT_EQ(source_to_world({1, 2, 3}, 'y'), Eigen::Vector3d(1, -3, 2));
  EXPECT_EQ(source_to_world({1, 2, 3}, 'z'), Eigen::Vector3d(1, 2, 3));
}

TEST(MeshImport, BadRegionsFilesGiveOneLineNamingTheFile) {
  const fs::path dir = scratch("bad_regions");
  const std::string ok_region = R"({"name": "a", "code": "k", "min": [0, 0, 0], "max": [1, 1, 1]})";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"version\": 1, \"up\": \"z\", \"regions\": [", "malformed JSON"},
      {R"({"version": 2, "up": "z", "regions": [)" + ok_region + "]}", "version"},
      {R"({"up": "z", "regions": [)" + ok_region + "]}", "version"},
      {R"({"version": 1, "up": "x", "regions": [)" + ok_region + "]}", "up"},
      {R"({"version": 1, "up": "z", "regions": []})", "regions"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "q", "min": [0,0,0], "max": [1,1,1]}]})", "unknown region code 'q'"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "k", "min": [0,0,2], "max": [1,1,1]}]})", "min > max"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "k", "min": [0,0], "max": [1,1,1]}]})", "min"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "k", "polygon": [[0,0],[1,0]], "floor": 0, "ceiling": 2}]})", "bad polygon"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "k", "polygon": [[0,0],[1,1],[1,0],[0,1]], "floor": 0, "ceiling": 2}]})", "crosses itself"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "k", "polygon": [[0,0],[1,0],[2,0]], "floor": 0, "ceiling": 2}]})", "no area"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "k", "polygon": [[0,0],[1,0],[1,1]], "floor": 2, "ceiling": 1}]})", "floor must be below ceiling"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "k", "polygon": [[0,0],[1,0],[1,1]]}]})", "floor"},
      {R"({"version": 1, "up": "z", "regions": [{"code": "k", "min": [0,0,0], "max": [1,1,1]}]})", "name"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "k"}]})", "either"},
      {R"({"version": 1, "up": "z", "regions": [{"name": "a", "code": "k", "min": [0,0,0], "max": [1,1,1], "polygon": [[0,0],[1,0],[1,1]], "floor": 0, "ceiling": 1}]})", "either"},
      {R"([1, 2])", "object"},
  };
  int k = 0;
  for (const auto& [text, expected] : cases) {
    const fs::path f = dir / ("case" + std::to_string(k++) + ".json");
    write_text(f, text);
    std::string msg;
    try {
      read_regions_file(f);
    } catch (const Error& e) {
      msg = e.what();
    }
    EXPECT_NE(msg.find(f.string()), std::string::npos) << text << " → " << msg;
    EXPECT_NE(msg.find(expected), std::string::npos) << text << " → " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(MeshImport, GltfHouseImportsConnected) {
  const auto t0 = std::chrono::steady_clock::now();
  const MeshImportResult& r = gltf_house();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("glTF house: %d viewpoints, %zu triangles, import %.3f s\n", r.building.nav.size(),
              r.building.mesh->num_triangles(), secs);
  expect_house_graph(r);
  const Building& b = r.building;
  EXPECT_GT(r.door_triangles, 0);
  EXPECT_GT(r.stair_triangles, 0);
  ASSERT_EQ(b.floors.size(), 2u);
  EXPECT_NEAR(b.floors[0].z_floor, 0.0, 1e-3);
  EXPECT_NEAR(b.floors[1].z_floor, 3.0, 1e-3);
  ASSERT_EQ(b.regions.size(), 5u);
  EXPECT_EQ(b.regions[kStairs].code, 's');
  EXPECT_EQ(b.regions[kStairs].floor, 0) << "a stair's floor is where it starts";
  EXPECT_EQ(b.regions[kBedroom].floor, 1);
  EXPECT_EQ(b.regions[kKitchen].floor, 0);
  // world-frame boxes from the y-up file
  EXPECT_NEAR(b.regions[kKitchen].box.min.y(), 0.1, 1e-9);
  EXPECT_NEAR(b.regions[kKitchen].box.max.z(), 2.7, 1e-9);
  EXPECT_FALSE(in_region(b.nav, kStairs).empty());
}

TEST(MeshImport, SmallestOverlappingRegionWins) {
  const Building& b = gltf_house().building;
  // The nook lies inside the kitchen: its viewpoints and floor carry the nook's index.
  const auto nook = in_region(b.nav, kNook);
  ASSERT_FALSE(nook.empty());
  for (int i : nook) {
    const auto& p = b.nav.viewpoints[i].position;
    EXPECT_TRUE(p.x() >= 8.0 && p.y() >= 5.0) << p.transpose();
    EXPECT_EQ(b.nav.viewpoints[i].region_code, 'd');
  }
  for (int i : in_region(b.nav, kKitchen)) {
    const auto& p = b.nav.viewpoints[i].position;
    EXPECT_FALSE(p.x() > 8.0 && p.y() > 5.0) << p.transpose();
  }
  // Triangles: the floor quad pieces and walls get regions by their centroid pushed off the surface.
  const TriangleMesh& m = *b.mesh;
  int nook_tris = 0, stair_tris = 0;
  for (size_t t = 0; t < m.num_triangles(); ++t) {
    nook_tris += m.tri_region[t] == kNook;
    stair_tris += m.tri_region[t] == kStairs;
  }
  EXPECT_GT(nook_tris, 0);
  EXPECT_GT(stair_tris, 0);
}

TEST(MeshImport, ObjHouseWithStairsFoundByNameOnly) {
  const MeshImportResult& r = obj_house();
  expect_house_graph(r);
  EXPECT_GT(r.stair_triangles, 0) << "OBJ keeps the Stair name on its group";
  EXPECT_GT(r.door_triangles, 0);
  EXPECT_EQ(r.building.regions.size(), 4u);
  EXPECT_EQ(r.building.floors.size(), 2u);
}

TEST(MeshImport, DoorWithoutItsNameBlocksAndWarns) {
  const Fixture f = write_house("panel", "glb", 'y', true, "Panel_1");
  const MeshImportResult r = import_mesh(f.mesh, f.regions, "house_panel");
  EXPECT_EQ(r.door_triangles, 0);
  EXPECT_FALSE(navigation_connected(r.building.nav)) << "a leaf not named door must block";
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("disconnected"), std::string::npos) << r.warnings.back();
}

TEST(MeshImport, RegionWithoutFloorWarns) {
  const Fixture f = write_house("nofloor", "glb", 'y', true);
  json j = house_regions('y', true);
  j["regions"].push_back(box_region("attic", "u", box(0, 0, 6.5, 10, 8, 9), 'y'));
  write_text(f.regions, j.dump());
  const MeshImportResult r = import_mesh(f.mesh, f.regions, "house_nofloor");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("attic"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(r.building.regions.size(), 6u);
}

TEST(MeshImport, TinyRegionStillGetsAViewpoint) {
  const Fixture f = write_house("tiny", "glb", 'y', true);
  json j = house_regions('y', true);
  // 15 cm square, between the probe lattice's columns
  j["regions"].push_back(box_region("umbrella stand", "c", box(4.45, 6.45, 0, 4.6, 6.6, 2.7), 'y'));
  write_text(f.regions, j.dump());
  const MeshImportResult r = import_mesh(f.mesh, f.regions, "house_tiny");
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_EQ(in_region(r.building.nav, 5).size(), 1u);
  EXPECT_TRUE(navigation_connected(r.building.nav));
}

TEST(MeshImport, PlyVertexColoursBecomeMaterials) {
  // a 4 × 4 m red floor, as a scan would carry colour: per vertex, no materials
  const fs::path dir = scratch("ply_colours");
  write_text(dir / "floor.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                                "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
                                "0 0 0 255 0 0\n4 0 0 255 0 0\n4 4 0 255 0 0\n0 4 0 255 0 0\n3 0 1 2\n3 0 2 3\n");
  write_text(dir / "regions.json", R"({"version": 1, "up": "z", "regions": [
    {"name": "yard", "code": "x", "min": [0, 0, 0], "max": [4, 4, 3]}]})");
  const MeshImportResult r = import_mesh(dir / "floor.ply", dir / "regions.json", "yard");
  const TriangleMesh& m = *r.building.mesh;
  ASSERT_EQ(m.num_triangles(), 2u);
  const Material& mat = m.materials[m.tri_material[0]];
  EXPECT_EQ(mat.name, "vertex_colour_700");
  EXPECT_TRUE(mat.albedo.isApprox(Eigen::Vector3f(1, 0, 0)));
  EXPECT_EQ(r.building.nav.size(), 4) << "a 2 m grid on 4 × 4 m less the margin";
  EXPECT_TRUE(navigation_connected(r.building.nav));
}

TEST(MeshImport, WrongUpAxisFindsNoFloor) {
  const Fixture f = write_house("wrong_up", "glb", 'y', true);
  // centimetres instead of the file's metres: every region floats beside the house
  json j = house_regions('y', true);
  for (json& r : j["regions"])
    for (const char* key : {"min", "max"})
      if (r.contains(key))
        for (json& x : r[key]) x = x.get<double>() * 100.0;
  j["regions"][1] = box_region("kitchen", "k", box(610, 10, 0, 990, 790, 270), 'y');
  write_text(f.regions, j.dump());
  std::string msg;
  try {
    import_mesh(f.mesh, f.regions, "x");
  } catch (const Error& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find(f.regions.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("no floor"), std::string::npos) << msg;
}

TEST(MeshImport, UnreadableMesh) {
  const fs::path dir = scratch("unreadable");
  write_text(dir / "broken.glb", "not a mesh at all");
  write_text(dir / "regions.json", house_regions('y', true).dump());
  for (const fs::path& mesh : {dir / "broken.glb", dir / "missing.obj"}) {
    std::string msg;
    try {
      import_mesh(mesh, dir / "regions.json", "x");
    } catch (const Error& e) {
      msg = e.what();
    }
    EXPECT_NE(msg.find(mesh.string()), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(MeshImport, WrittenBuildingLoadsBack) {
  const fs::path dir = scratch("written") / "house_gltf";
  write_building(gltf_house().building, dir);
  const Building b = load_building(dir);
  EXPECT_EQ(b.nav.size(), gltf_house().building.nav.size());
  EXPECT_TRUE(navigation_connected(b.nav));
  EXPECT_EQ(b.regions.size(), 5u);
  ASSERT_TRUE(b.mesh);
  int passable = 0;
  for (uint8_t f : b.mesh->tri_flags) passable += (f & kTriPassable) != 0;
  EXPECT_GT(passable, 0) << "door leaves stay passable in mesh.glb";
}

// ---- the binary -------------------------------------------------------------------------------

namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(const std::string& args) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "mesh_import" / "cli_logs";
  fs::create_directories(dir);
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  static int k = 0;
  const fs::path out = dir / (name + std::to_string(k) + ".out"), err = dir / (name + std::to_string(k++) + ".err");
  const int status = std::system((std::string(TOPONAV_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string()).c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  return {WEXITSTATUS(status), slurp(out), slurp(err)};
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(MeshImportCli, ImportThenInfoMapPano) {
  const Fixture f = write_house("cli", "glb", 'y', true);
  const fs::path out = f.mesh.parent_path() / "buildings" / "my_house";
  const CliRun r = run("import-mesh " + f.mesh.string() + " --regions " + f.regions.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // connected: no warning
  for (const char* file : {"connectivity.json", "vp2room_label.json", "building.json", "mesh.glb"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  std::ifstream in(out / "vp2room_label.json");
  const json labels = json::parse(in);
  EXPECT_TRUE(labels["pano_info"].contains("my_house"));

  const CliRun info = run("info --json " + out.string());
  ASSERT_EQ(info.code, 0) << info.err;
  const json j = json::parse(info.out);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["floors"], 2);
  EXPECT_EQ(j["regions"], 5);
  EXPECT_EQ(run("map " + out.string() + " --out " + (out.parent_path() / "map.png").string()).code, 0);
  EXPECT_TRUE(fs::exists(out.parent_path() / "map.png"));
  const Building b = load_building(out, false);
  const int vp = in_region(b.nav, kKitchen).front();
  const CliRun pano = run("pano " + out.string() + " --viewpoint " + b.nav.viewpoints[vp].id + " --heading 270 --out " +
                       (out.parent_path() / "pano.png").string());
  EXPECT_EQ(pano.code, 0) << pano.err;
  EXPECT_TRUE(fs::exists(out.parent_path() / "pano.png"));
}

TEST(MeshImportCli, TheShippedSampleImports) {
  // resources/samples/ holds this fixture so the README's example runs on a fresh clone: the same
  // bytes as the test writes, and it imports
  const Fixture f = write_house("sample", "glb", 'y', true);
  const fs::path samples = fs::path(TOPONAV_SOURCE_DIR) / "resources" / "samples";
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(samples / "house.glb"), bytes(f.mesh)) << "the sample mesh is the fixture's (rewrite it from the test's output)";
  EXPECT_EQ(json::parse(bytes(samples / "house_regions.json")), json::parse(bytes(f.regions)));
  const fs::path out = f.mesh.parent_path() / "buildings" / "house";
  const CliRun r = run("import-mesh " + (samples / "house.glb").string() + " --regions " + (samples / "house_regions.json").string() +
                       " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "building.json"));
}

TEST(MeshImportCli, BadRegionsOneLineNonZeroNothingWritten) {
  const Fixture f = write_house("cli_bad", "glb", 'y', true);
  json j = house_regions('y', true);
  j["regions"][1]["code"] = "kitchen";
  write_text(f.regions, j.dump());
  const fs::path parent = f.mesh.parent_path() / "buildings";
  const CliRun r = run("import-mesh " + f.mesh.string() + " --regions " + f.regions.string() + " --out " +
                    (parent / "my_house").string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(f.regions.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown region code"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(parent)) << "nothing written, not even the parent folder";

  const CliRun bad_mesh = run("import-mesh " + (f.mesh.parent_path() / "nope.fbx").string() + " --regions " +
                           f.regions.string() + " --out " + (parent / "my_house").string());
  EXPECT_NE(bad_mesh.code, 0);
  EXPECT_EQ(lines(bad_mesh.err), 1) << bad_mesh.err;
  EXPECT_FALSE(fs::exists(parent));
}

TEST(MeshImportCli, RefusesToReplaceAFolderThatIsNotABuilding) {
  const Fixture f = write_house("cli_keep", "glb", 'y', true);
  const fs::path keep = f.mesh.parent_path() / "documents";
  fs::create_directories(keep);
  write_text(keep / "letter.txt", "keep me");
  const CliRun r = run("import-mesh " + f.mesh.string() + " --regions " + f.regions.string() + " --out " + keep.string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_TRUE(fs::exists(keep / "letter.txt"));
}
