// The simulator on a generated building and on a graph-only copy of it.
#include <gtest/gtest.h>

#include <filesystem>

#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/procgen/generator.h"
#include "sim/simulator.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav::sim;
namespace fs = std::filesystem;

namespace {
std::shared_ptr<const Building> sample() {
  static auto b = std::make_shared<const Building>(generate_building("test", 4, 1, toponav::test::fixture_furniture()));
  return b;
}
}  // namespace

TEST(Simulator, CandidatesAreTheNavigableNeighbours) {
  SimulatorConfig cfg;
  cfg.pano_width = 64;
  cfg.pano_height = 32;
  Simulator sim(sample(), cfg);
  const auto& g = sample()->nav;
  const Observation o = sim.reset({g.viewpoints[0].id, 0.5});
  EXPECT_EQ(o.viewpoint_index, 0);
  ASSERT_TRUE(o.panorama);
  EXPECT_EQ(o.panorama->width, 64);
  const auto nb = g.neighbours(0);
  ASSERT_EQ(o.candidates.size(), nb.size());
  for (size_t i = 0; i < nb.size(); ++i) {
    const Candidate& c = o.candidates[i];
    EXPECT_EQ(c.index, nb[i]);
    const Eigen::Vector3d d = g.viewpoints[nb[i]].position - o.position;
    EXPECT_NEAR(c.distance, d.norm(), 1e-9);
    // heading 0 = +y, clockwise: the direction (sin h, cos h) points at the candidate
    EXPECT_NEAR(std::sin(c.heading) * d.y() - std::cos(c.heading) * d.x(), 0.0, 1e-9);
    EXPECT_GT(std::sin(c.heading) * d.x() + std::cos(c.heading) * d.y(), 0.0);
  }
}

TEST(Simulator, StepMovesAndFacesTheHop) {
  Simulator sim(sample(), {.render = false});
  const auto& g = sample()->nav;
  Observation o = sim.reset({g.viewpoints[0].id, 0.0});
  ASSERT_FALSE(o.candidates.empty());
  const Candidate c = o.candidates.front();
  o = sim.step(Action::move_to(c.viewpoint));
  EXPECT_EQ(o.viewpoint, c.viewpoint);
  EXPECT_NEAR(o.heading, c.heading, 1e-12);
  EXPECT_FALSE(o.panorama);
  EXPECT_THROW(sim.step(Action::move_to("nowhere")), Error);
  o = sim.step(Action::stop());
  EXPECT_TRUE(o.done);
  EXPECT_THROW(sim.step(Action::stop()), Error);
  EXPECT_THROW(sim.reset({"nowhere", 0.0}), Error);
}

TEST(Simulator, SeesObjectsOfItsRoom) {
  Simulator sim(sample(), {.render = false});
  int seen = 0;
  for (const auto& v : sample()->nav.viewpoints) {
    const Observation o = sim.reset({v.id, 0.0});
    for (const auto& obj : o.objects) {
      EXPECT_LE(obj.distance, 5.0);
      ++seen;
    }
  }
  EXPECT_GT(seen, 0);
}

TEST(Simulator, GraphOnlyBuildingHasNoPanorama) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "simulator" / sample()->id;
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_nav_files(*sample(), dir);
  auto b = std::make_shared<const Building>(load_building(dir));
  ASSERT_FALSE(b->has_geometry());
  Simulator sim(b);
  const Observation o = sim.reset({b->nav.viewpoints[0].id, 0.0});
  EXPECT_FALSE(o.panorama);
  EXPECT_TRUE(o.objects.empty());
  EXPECT_EQ(o.candidates.size(), b->nav.neighbours(0).size());
}

// The simulator's panorama cache: a revisit (here: a copy resetting where the original started)
// is served from the cache, with the very bytes a fresh render gives.
TEST(Simulator, RevisitsComeFromTheSharedPanoramaCache) {
  SimulatorConfig cfg;
  cfg.pano_width = 64;
  cfg.pano_height = 32;
  Simulator sim(sample(), cfg);
  const auto& g = sample()->nav;
  const Observation first = sim.reset({g.viewpoints[0].id, 0.25});
  EXPECT_EQ(sim.cache_stats().misses, 1u);
  Simulator branch = sim;  // copies share the cache
  const Observation again = branch.reset({g.viewpoints[0].id, 0.25});
  EXPECT_EQ(sim.cache_stats().hits, 1u);
  EXPECT_EQ(again.panorama.get(), first.panorama.get());  // the cached view itself

  SimulatorConfig no_cache = cfg;
  no_cache.cache_bytes = 0;
  Simulator fresh(sample(), no_cache);
  const Observation f = fresh.reset({g.viewpoints[0].id, 0.25});
  EXPECT_EQ(fresh.cache_stats().misses, 0u);
  ASSERT_TRUE(f.panorama);
  EXPECT_EQ(f.panorama->rgb, first.panorama->rgb);
  EXPECT_EQ(f.panorama->depth, first.panorama->depth);
  EXPECT_EQ(f.panorama->region, first.panorama->region);
}
