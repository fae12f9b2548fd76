// RoomLights' culling tests against traced rays: whatever they call clear must be unoccluded,
// whatever they call blocked must be occluded (the renderer then skips those rays).
#include <gtest/gtest.h>

#include <random>

#include "sim/ray_scene.h"
#include "sim/render/room_lights.h"
#include "tests/sim/render_fixture.h"

namespace toponav::sim {
namespace {

const Eigen::Vector3f kSun = Eigen::Vector3f(0.35f, -0.55f, 0.76f).normalized();

/// A random point on a random face of the box or of one of its occluders, nudged 1 mm inwards
/// or outwards so it lies where a shaded hit's shadow-ray origin would.
Eigen::Vector3f surface_point(const RoomLight& L, std::mt19937& rng, bool& on_room) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  on_room = L.occluders.empty() || u(rng) < 0.5f;
  const Aabb& b = on_room ? L.box : L.occluders[std::uniform_int_distribution<size_t>(0, L.occluders.size() - 1)(rng)];
  Eigen::Vector3f p;
  for (int k = 0; k < 3; ++k) p[k] = b.lo[k] + u(rng) * (b.hi[k] - b.lo[k]);
  const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
  const bool hi = u(rng) < 0.5f;
  const bool is_box = &b == &L.box;
  p[axis] = hi ? b.hi[axis] : b.lo[axis];
  p[axis] += ((hi != is_box) ? 1e-3f : -1e-3f);  // into the room's free space
  return p;
}

TEST(RoomLights, OnePerRegionUnderTheBoxTopWithACeiling) {
  const Building b = test::two_room_building();
  const RoomLights lights(*b.mesh, b.regions, kSun, 0.3f);
  ASSERT_EQ(lights.lights().size(), 2u);
  const RoomLight* bed = lights.find(0);
  ASSERT_NE(bed, nullptr);
  EXPECT_EQ(lights.find(7), nullptr);
  EXPECT_TRUE(bed->lamp);
  EXPECT_NEAR(bed->a.z(), 2.4f, 1e-5f);
  // 4.9 × 3.9 m: a short line along x, centred.
  EXPECT_NEAR(0.5f * (bed->a.x() + bed->b.x()), 2.5f, 1e-5f);
  EXPECT_GT(bed->b.x() - bed->a.x(), 0.5f);
  EXPECT_EQ(bed->a.y(), bed->b.y());
  EXPECT_EQ(bed->occluders.size(), 2u);  // bed and nightstand
  EXPECT_EQ(RoomLights::nearest(*bed, {0.0f, 0.0f, 0.0f}), bed->a);
}

TEST(RoomLights, NoLampWithoutACeiling) {
  Building b = test::two_room_building();
  // Drop the kitchen's ceiling (triangles 2 and 3 of its first quads): an open porch.
  TriangleMesh& m = *b.mesh;
  for (size_t t = 0; t < m.triangles.size(); ++t)
    if (m.tri_region[t] == 1 && m.materials[m.tri_material[t]].name == "ceiling_white") m.tri_region[t] = -5;
  for (size_t t = m.triangles.size(); t-- > 0;)
    if (m.tri_region[t] == -5) {
      m.triangles.erase(m.triangles.begin() + t);
      m.tri_region.erase(m.tri_region.begin() + t);
      m.tri_object.erase(m.tri_object.begin() + t);
      m.tri_material.erase(m.tri_material.begin() + t);
      m.tri_flags.erase(m.tri_flags.begin() + t);
    }
  const RoomLights lights(m, b.regions, kSun, 0.3f);
  EXPECT_TRUE(lights.find(0)->lamp);
  EXPECT_FALSE(lights.find(1)->lamp);
}

TEST(RoomLights, CulledRaysAgreeWithTracedRays) {
  const Building b = test::two_room_building();
  const RayScene scene(*b.mesh);
  const RoomLights lights(*b.mesh, b.regions, kSun, 0.3f);
  std::mt19937 rng(7);
  int room_samples = 0, clear = 0, blocked = 0, traced_lit_sun = 0;
  for (const RoomLight& L : lights.lights())
    for (int i = 0; i < 4000; ++i) {
      bool on_room = false;
      const Eigen::Vector3f p = surface_point(L, rng, on_room);
      const Eigen::Vector3f q = RoomLights::nearest(L, p);
      room_samples += on_room;
      if (RoomLights::surely_clear(L, p, q)) {
        clear += on_room;
        EXPECT_FALSE(scene.occluded(p, q)) << "claimed clear: " << p.transpose() << " -> " << q.transpose();
      }
      if (RoomLights::surely_blocked(L, p, kSun)) {
        ++blocked;
        EXPECT_TRUE(scene.occluded(p, p + 50.0f * kSun)) << "claimed blocked: " << p.transpose();
      } else {
        traced_lit_sun += !scene.occluded(p, p + 50.0f * kSun);
      }
    }
  // The culling must be worth having: most lamp rays from walls, floors and ceilings and most
  // sun rays need no tracing (rays from furniture surfaces start inside an occluder's box).
  EXPECT_GT(clear, room_samples * 6 / 10);
  EXPECT_GT(blocked, 8000 * 6 / 10);
  EXPECT_GT(traced_lit_sun, 20);  // and some points do see the sun through the windows
}

TEST(RoomLights, WindowCellsAreNeverCalledCovered) {
  const Building b = test::two_room_building();
  const RoomLights lights(*b.mesh, b.regions, kSun, 0.3f);
  const RoomLight& bed = *lights.find(0);
  const FaceGrid& south = bed.faces[2];  // y min face: the sun (−y) leaves through it
  ASSERT_EQ(south.axis, 1);
  // In-plane axes of the y face are z then x.
  EXPECT_FALSE(south.surely_covered(1.5f, 2.3f));  // the window's middle
  EXPECT_FALSE(south.surely_covered(0.91f, 1.52f));  // just inside its corner
  EXPECT_TRUE(south.surely_covered(0.5f, 2.3f));   // below the sill
  EXPECT_TRUE(south.surely_covered(1.5f, 4.0f));   // beside it
  EXPECT_GT(bed.faces[5].coverage, 0.99f);         // the ceiling
}

TEST(RoomLights, OcclusionDarkensCornersAndContactOnly) {
  const Building b = test::two_room_building();
  const RoomLights lights(*b.mesh, b.regions, kSun, 0.3f);
  const RoomLight& bed = *lights.find(0);
  EXPECT_EQ(RoomLights::occlusion(bed, {2.5f, 2.0f, 0.0f}), 0.0f);     // mid-floor
  EXPECT_GT(RoomLights::occlusion(bed, {4.9f, 0.1f, 0.0f}), 0.5f);     // a corner
  EXPECT_GT(RoomLights::occlusion(bed, {1.0f, 1.9f, 0.0f}), 0.3f);     // the floor by the bed
  EXPECT_EQ(RoomLights::occlusion(bed, {20.0f, 2.0f, 1.0f}), 0.0f);    // outside the box
}

}  // namespace
}  // namespace toponav::sim
