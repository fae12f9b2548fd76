// import-mesh on spiral stairs: a wide one found from its stairs region alone, and one of a real
// house's size (winders under the landing slab), found by node name and by region.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/import/mesh_export.h"
#include "sim/import/mesh_import.h"
#include "sim/navigability.h"
#include "tests/sim/import/ifc_writer.h"
#include "tests/sim/import/mesh_fixture.h"

using namespace toponav::sim;
using namespace toponav::test::mesh;

namespace {

constexpr int kSpiralTreads = 15;
constexpr double kSpiralRise = 3.0 / (kSpiralTreads + 1);

}  // namespace

// ---- a spiral stair, found from its stairs region alone (PLY keeps no node names) ----------------

namespace {

constexpr double kSpiralX = 1.6, kSpiralY = 1.6, kSpiralR = 1.2;

/// A 8 × 5 m two-storey box with a spiral stair of 16 risers per turn round a column at
/// (1.6, 1.6), in a square stairwell; one room per floor.
std::vector<MeshPart> spiral_house() {
  std::vector<MeshPart> parts;
  parts.push_back(part("Shell",
                       {box(-0.1, -0.1, -0.2, 8.1, 5.1, 0.0), box(-0.1, -0.1, 5.7, 8.1, 5.1, 5.9),
                        box(-0.1, -0.1, 0, 0.1, 5.1, 5.7), box(7.9, -0.1, 0, 8.1, 5.1, 5.7),
                        box(0.1, -0.1, 0, 7.9, 0.1, 5.7), box(0.1, 4.9, 0, 7.9, 5.1, 5.7),
                        // first floor round the stairwell x, y in 0.4..2.8
                        box(0.1, 0.1, 2.7, 0.4, 4.9, 3.0), box(2.8, 0.1, 2.7, 7.9, 4.9, 3.0),
                        box(0.4, 0.1, 2.7, 2.8, 0.4, 3.0), box(0.4, 2.8, 2.7, 2.8, 4.9, 3.0),
                        box(kSpiralX - 0.1, kSpiralY - 0.1, 0, kSpiralX + 0.1, kSpiralY + 0.1, 3.0)},
                       "plaster", {0.85f, 0.85f, 0.82f}));
  MeshPart spiral;
  spiral.name = "Spiral";
  const int m = spiral.mesh.material("steel", {0.5f, 0.5f, 0.55f});
  const double step = 2 * 3.14159265358979 / (kSpiralTreads + 1);
  for (int k = 1; k <= kSpiralTreads; ++k) {
    const double a0 = (k - 1) * step, a1 = k * step, top = k * kSpiralRise, bottom = top - 0.05;
    auto at = [&](double r, double a, double z) {
      return Eigen::Vector3f(kSpiralX + r * std::cos(a), kSpiralY + r * std::sin(a), z);
    };
    const auto i0 = [&](double z) { return at(0.1, a0, z); };
    const auto o0 = [&](double z) { return at(kSpiralR, a0, z); };
    const auto o1 = [&](double z) { return at(kSpiralR, a1, z); };
    const auto i1 = [&](double z) { return at(0.1, a1, z); };
    spiral.mesh.add_quad(i0(top), o0(top), o1(top), i1(top), -1, -1, m);
    spiral.mesh.add_quad(i0(bottom), i1(bottom), o1(bottom), o0(bottom), -1, -1, m);
    spiral.mesh.add_quad(i0(bottom), o0(bottom), o0(top), i0(top), -1, -1, m);
    spiral.mesh.add_quad(i1(bottom), i1(top), o1(top), o1(bottom), -1, -1, m);
    spiral.mesh.add_quad(o0(bottom), o1(bottom), o1(top), o0(top), -1, -1, m);
  }
  parts.push_back(spiral);
  return parts;
}

}  // namespace

TEST(MeshImport, SpiralStairLinksFloors) {
  const fs::path dir = scratch("spiral");
  export_mesh_parts(spiral_house(), dir / "spiral.ply", "ply", 'z');
  json regions = json::array();
  regions.push_back(box_region("living room", "l", box(0.1, 0.1, 0, 7.9, 4.9, 2.7), 'z'));
  regions.push_back(box_region("bedroom", "b", box(0.1, 0.1, 3.0, 7.9, 4.9, 5.7), 'z'));
  regions.push_back(box_region("spiral stairs", "s", box(0.4, 0.4, 0, 2.8, 2.8, 5.7), 'z'));
  write_text(dir / "regions.json", json{{"version", 1}, {"up", "z"}, {"regions", regions}}.dump());
  const MeshImportResult r = import_mesh(dir / "spiral.ply", dir / "regions.json", "spiral");
  const NavGraph& g = r.building.nav;
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_TRUE(navigation_connected(g));
  EXPECT_EQ(r.stair_triangles, 0) << "no node names in PLY: the stairs region alone finds the treads";
  int treads = 0;
  for (const Viewpoint& v : g.viewpoints) {
    const double z = floor_z(v);
    if (z < 0.1 || z > 2.9) continue;
    ++treads;
    EXPECT_NEAR(z / kSpiralRise, std::round(z / kSpiralRise), 1e-3) << "not on a tread: " << z;
    EXPECT_EQ(v.region_code, 's');
  }
  EXPECT_GE(treads, 4);
  for (int i = 0; i < g.size(); ++i)
    for (int j : g.neighbours(i)) EXPECT_LE(std::abs(floor_z(g.viewpoints[i]) - floor_z(g.viewpoints[j])), 1.2 + 1e-6);
}

// ---- a spiral stair of a real house's size ----------------------------------------------------
//
// Like the one of issue 15's two-storey IFC house: 1.6 m across round a 0.2 m newel, 17 risers
// of 18 cm winding one full turn between floors 3.06 m apart, and the upper floor's slab reaching
// over the first treads as the landing one arrives on. The treads stack under each other within
// 2 m; every hop must rise at most max_rise, so the flight has to be walked tread by tread.

namespace {

constexpr double kNewelX = 1.2, kNewelY = 1.2, kTightR = 0.8, kNewelR = 0.1;
constexpr int kSpiralRisers = 17;
constexpr double kTightRise = 0.18, kUpper = kSpiralRisers * kTightRise;  // 3.06 m
constexpr double kTurn = 2 * 3.14159265358979 / kSpiralRisers;           // one tread's angle

/// A triangle fan slab over the angles [a0, a1] of the stair's circle, between z0 and z1.
void add_wedge(TriangleMesh& mesh, double a0, double a1, double r0, double r1, double z0, double z1, int material) {
  auto at = [&](double r, double a, double z) {
    return Eigen::Vector3f(kNewelX + r * std::cos(a), kNewelY + r * std::sin(a), z);
  };
  mesh.add_quad(at(r0, a0, z1), at(r1, a0, z1), at(r1, a1, z1), at(r0, a1, z1), -1, -1, material);
  mesh.add_quad(at(r0, a0, z0), at(r0, a1, z0), at(r1, a1, z0), at(r1, a0, z0), -1, -1, material);
  mesh.add_quad(at(r0, a0, z0), at(r1, a0, z0), at(r1, a0, z1), at(r0, a0, z1), -1, -1, material);
  mesh.add_quad(at(r0, a1, z0), at(r0, a1, z1), at(r1, a1, z1), at(r1, a1, z0), -1, -1, material);
  mesh.add_quad(at(r1, a0, z0), at(r1, a1, z0), at(r1, a1, z1), at(r1, a0, z1), -1, -1, material);
  mesh.add_quad(at(r0, a0, z0), at(r0, a0, z1), at(r0, a1, z1), at(r0, a1, z0), -1, -1, material);
}

/// A 7 × 5 m house, two storeys; the stairwell is the square x, y in 0.4..2.0 round the newel.
std::vector<MeshPart> tight_spiral_house(const std::string& stair_name) {
  const double slab0 = kUpper - 0.2;
  std::vector<MeshPart> parts;
  parts.push_back(part("Walls",
                       {box(-0.1, -0.1, -0.2, 7.1, 5.1, 0.0), box(-0.1, -0.1, 5.9, 7.1, 5.1, 6.1),
                        box(-0.1, -0.1, 0, 0.1, 5.1, 5.9), box(6.9, -0.1, 0, 7.1, 5.1, 5.9),
                        box(0.1, -0.1, 0, 6.9, 0.1, 5.9), box(0.1, 4.9, 0, 6.9, 5.1, 5.9)},
                       "plaster", {0.85f, 0.85f, 0.82f}));
  // the upper floor: all round the stairwell, and over the stair's first quarter turn (the
  // landing one steps onto from the last tread, a full turn above the first ones)
  MeshPart floor = part("Slab", {box(0.1, 0.1, slab0, 0.4, 4.9, kUpper), box(2.0, 0.1, slab0, 6.9, 4.9, kUpper),
                                 box(0.4, 0.1, slab0, 2.0, 0.4, kUpper), box(0.4, 2.0, slab0, 2.0, 4.9, kUpper)},
                        "concrete", {0.7f, 0.7f, 0.7f});
  const int concrete = floor.mesh.material("concrete", {0.7f, 0.7f, 0.7f});
  // tread 16 (at angles 15..16 turns of a tread) rises onto the landing: angles 16..20, the last
  // three of them over treads 1..3
  add_wedge(floor.mesh, (kSpiralRisers - 1) * kTurn, (kSpiralRisers + 3) * kTurn, kNewelR, kTightR + 0.05, slab0, kUpper, concrete);
  parts.push_back(floor);
  MeshPart stair;
  stair.name = stair_name;
  const int wood = stair.mesh.material("oak", {0.55f, 0.40f, 0.26f});
  stair.mesh.add_box(box(kNewelX - kNewelR, kNewelY - kNewelR, 0, kNewelX + kNewelR, kNewelY + kNewelR, kUpper), -1, -1, wood);
  // treads 1..16 (the 17th riser arrives on the landing), 4 cm thick, each a little wider than
  // its share of the turn so consecutive treads overlap as real ones do
  for (int k = 1; k < kSpiralRisers; ++k) {
    const double a0 = (k - 1) * kTurn, a1 = k * kTurn + 0.05, top = k * kTightRise;
    add_wedge(stair.mesh, a0, a1, kNewelR, kTightR, top - 0.04, top, wood);
    // a baluster at the tread's outer end, and the handrail 0.9 m above the treads
    const double am = 0.5 * (a0 + a1), bx = kNewelX + (kTightR - 0.04) * std::cos(am), by = kNewelY + (kTightR - 0.04) * std::sin(am);
    stair.mesh.add_box(box(bx - 0.015, by - 0.015, top, bx + 0.015, by + 0.015, top + 0.9), -1, -1, wood);
    add_wedge(stair.mesh, a0, a1, kTightR - 0.06, kTightR - 0.02, top + 0.86, top + 0.9, wood);
  }
  parts.push_back(stair);
  return parts;
}

json tight_spiral_regions() {
  json regions = json::array();
  regions.push_back(box_region("hall", "h", box(0.1, 0.1, 0, 6.9, 4.9, kUpper - 0.2), 'z'));
  regions.push_back(box_region("bedroom", "b", box(0.1, 0.1, kUpper, 6.9, 4.9, 5.9), 'z'));
  regions.push_back(box_region("stairs", "s", box(0.4, 0.4, 0, 2.0, 2.0, 5.9), 'z'));
  return json{{"version", 1}, {"up", "z"}, {"regions", regions}};
}

void expect_walked_tread_by_tread(const MeshImportResult& r) {
  const NavGraph& g = r.building.nav;
  for (const std::string& w : r.warnings) ADD_FAILURE() << "warning: " << w;
  EXPECT_TRUE(navigation_connected(g)) << "the two floors are not connected";
  std::vector<double> treads;
  bool ground = false, upper = false;
  for (const Viewpoint& v : g.viewpoints) {
    const double z = floor_z(v);
    ground = ground || std::abs(z) < 0.05;
    upper = upper || std::abs(z - kUpper) < 0.05;
    if (z > 0.1 && z < kUpper - 0.1) {
      treads.push_back(z);
      EXPECT_NEAR(z / kTightRise, std::round(z / kTightRise), 1e-3) << "not on a tread: " << z;
    }
  }
  EXPECT_TRUE(ground && upper);
  std::sort(treads.begin(), treads.end());
  if (std::getenv("TOPONAV_TEST_VERBOSE")) {
    std::string t;
    for (double z : treads) t += " " + std::to_string(z).substr(0, 4);
    std::printf("%d viewpoints; on treads:%s\n", g.size(), t.c_str());
  }
  ASSERT_FALSE(treads.empty());
  EXPECT_LE(treads.front(), 1.2) << "no tread viewpoint within a hop of the ground floor";
  EXPECT_GE(treads.back(), kUpper - 1.2) << "no tread viewpoint within a hop of the upper floor";
  for (size_t i = 1; i < treads.size(); ++i) EXPECT_LE(treads[i] - treads[i - 1], 1.2) << "a gap in the flight";
  for (int i = 0; i < g.size(); ++i)
    for (int j : g.neighbours(i)) EXPECT_LE(std::abs(floor_z(g.viewpoints[i]) - floor_z(g.viewpoints[j])), 1.2 + 1e-6);
}

}  // namespace

TEST(MeshImport, RealSizeSpiralStairUnderItsLandingIsWalkedByName) {
  const fs::path dir = scratch("tight_spiral_gltf");
  export_mesh_parts(tight_spiral_house("IfcStairFlight_12"), dir / "house.glb", "glb2", 'z');
  write_text(dir / "regions.json", tight_spiral_regions().dump());
  const MeshImportResult r = import_mesh(dir / "house.glb", dir / "regions.json", "tight_spiral");
  EXPECT_GT(r.stair_triangles, 0) << "the IfcStairFlight node names the treads";
  expect_walked_tread_by_tread(r);
}

// The same house as an IFC2X3 file, read by assimp's IFC importer as a BIM export is: walls,
// the upper slab and an IfcStairFlight, each a faceted B-rep contained in its storey.
TEST(MeshImport, RealSizeSpiralStairUnderItsLandingIsWalkedFromAnIfcFile) {
  const fs::path dir = scratch("tight_spiral_ifc");
  const std::vector<MeshPart> parts = tight_spiral_house("Flight 1");
  ASSERT_EQ(parts.size(), 3u);
  toponav::test::ifc::Writer::write(dir / "house.ifc",
                           {{"IFCWALL", "Basic Wall", 0, &parts[0]}, {"IFCSLAB", "Floor", 1, &parts[1]},
                            {"IFCSTAIRFLIGHT", "Flight 1", 0, &parts[2]}},
                           {0.0, kUpper});
  write_text(dir / "regions.json", tight_spiral_regions().dump());
  const MeshImportResult r = import_mesh(dir / "house.ifc", dir / "regions.json", "tight_spiral");
  size_t triangles = 0;
  for (const MeshPart& p : parts) triangles += p.mesh.num_triangles();
  EXPECT_EQ(r.building.mesh->num_triangles(), triangles) << "every face of the IFC file imported";
  EXPECT_GT(r.stair_triangles, 0) << "the IfcStairFlight names the treads";
  expect_walked_tread_by_tread(r);
}

TEST(MeshImport, RealSizeSpiralStairUnderItsLandingIsWalkedByRegion) {
  const fs::path dir = scratch("tight_spiral_ply");
  export_mesh_parts(tight_spiral_house("Spiral"), dir / "house.ply", "ply", 'z');
  write_text(dir / "regions.json", tight_spiral_regions().dump());
  const MeshImportResult r = import_mesh(dir / "house.ply", dir / "regions.json", "tight_spiral");
  expect_walked_tread_by_tread(r);
}

