// PanoramaCache: hits return the very bytes of a fresh render, LRU eviction by bytes and by
// count, exact keys, and concurrent use.
#include <gtest/gtest.h>

#include <thread>

#include "sim/error.h"
#include "sim/render/panorama_cache.h"
#include "tests/sim/render_fixture.h"

namespace toponav::sim {
namespace {

std::shared_ptr<const PanoramaRenderer> renderer(const Building& b) {
  RenderConfig c;
  c.threads = 1;
  return std::make_shared<const PanoramaRenderer>(b, c);
}

TEST(PanoramaCache, HitsReturnTheRenderedBytes) {
  const Building b = test::two_room_building();
  const auto r = renderer(b);
  PanoramaCache cache(r, b);
  const auto a = cache.panorama(0, 0.5, 64, 32);
  const auto again = cache.panorama(0, 0.5, 64, 32);
  EXPECT_EQ(a.get(), again.get());
  const RenderOutput fresh = r->render_panorama(b.nav.viewpoints[0].position.cast<float>(), 0.5, 64, 32);
  EXPECT_EQ(a->rgb, fresh.rgb);
  EXPECT_EQ(a->depth, fresh.depth);
  EXPECT_EQ(a->region, fresh.region);

  const auto crop = cache.perspective(1, 0.5, 0.1, 1.0, 32, 24);
  EXPECT_EQ(crop->width, 32);
  EXPECT_NE(crop.get(), a.get());
  const PanoramaCacheStats s = cache.stats();
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.misses, 2u);
  EXPECT_EQ(s.entries, 2u);
  EXPECT_EQ(s.bytes, PanoramaCache::bytes_of(*a) + PanoramaCache::bytes_of(*crop));
}

TEST(PanoramaCache, KeysAreExact) {
  const Building b = test::two_room_building();
  PanoramaCache cache(renderer(b), b);
  const auto a = cache.panorama(0, 0.0, 16, 8);
  EXPECT_EQ(cache.panorama(0, -0.0, 16, 8).get(), a.get());       // −0 renders as +0
  EXPECT_NE(cache.panorama(0, 1e-12, 16, 8).get(), a.get());      // any other angle is a miss
  EXPECT_NE(cache.panorama(1, 0.0, 16, 8).get(), a.get());
  EXPECT_NE(cache.panorama(0, 0.0, 16, 9).get(), a.get());
  EXPECT_NE(cache.perspective(0, 0.0, 0.0, 1.0, 16, 8).get(), a.get());
  EXPECT_EQ(cache.stats().entries, 5u);
}

TEST(PanoramaCache, EvictsTheLeastRecentlyUsed) {
  const Building b = test::two_room_building();
  const size_t one = PanoramaCache::bytes_of(renderer(b)->render_panorama({2.5f, 2, 1.5f}, 0, 32, 16));
  PanoramaCacheConfig cfg;
  cfg.capacity_bytes = 2 * one + one / 2;  // room for two
  PanoramaCache cache(renderer(b), b, cfg);
  const auto a = cache.panorama(0, 0.0, 32, 16);
  cache.panorama(0, 1.0, 32, 16);
  cache.panorama(0, 0.0, 32, 16);  // a is now the most recent
  cache.panorama(0, 2.0, 32, 16);  // evicts heading 1.0
  ViewKey k;
  k.viewpoint = 0;
  k.width = 32;
  k.height = 16;
  k.heading = 1.0;
  EXPECT_EQ(cache.find(k), nullptr);
  k.heading = 0.0;
  EXPECT_EQ(cache.find(k).get(), a.get());
  EXPECT_EQ(cache.stats().evictions, 1u);
  EXPECT_LE(cache.stats().bytes, cfg.capacity_bytes);

  PanoramaCacheConfig few;
  few.max_entries = 1;
  PanoramaCache tiny(renderer(b), b, few);
  const auto kept = tiny.panorama(0, 0.0, 32, 16);
  tiny.panorama(1, 0.0, 32, 16);
  EXPECT_EQ(tiny.stats().entries, 1u);
  EXPECT_EQ(kept->width, 32);  // an evicted view stays valid for its holder
  tiny.clear();
  EXPECT_EQ(tiny.stats().entries, 0u);
  EXPECT_EQ(tiny.stats().bytes, 0u);
}

TEST(PanoramaCache, ConcurrentUseGivesTheSameViews) {
  const Building b = test::two_room_building();
  const auto r = renderer(b);
  PanoramaCacheConfig cfg;
  cfg.max_entries = 4;  // force evictions while threads read
  PanoramaCache cache(r, b, cfg);
  std::vector<RenderOutput> want;
  for (int k = 0; k < 6; ++k)
    want.push_back(r->render_panorama(b.nav.viewpoints[k % 2].position.cast<float>(), 0.3 * k, 24, 12));
  std::vector<std::thread> pool;
  std::atomic<int> wrong{0};
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      for (int i = 0; i < 60; ++i) {
        const int k = (i * 7 + t) % 6;
        if (cache.panorama(k % 2, 0.3 * k, 24, 12)->rgb != want[k].rgb) ++wrong;
      }
    });
  for (auto& th : pool) th.join();
  EXPECT_EQ(wrong.load(), 0);
  const PanoramaCacheStats s = cache.stats();
  EXPECT_EQ(s.hits + s.misses, 240u);
  EXPECT_LE(s.entries, 4u);
}

TEST(PanoramaCache, RejectsBadInput) {
  const Building b = test::two_room_building();
  PanoramaCache cache(renderer(b), b);
  EXPECT_THROW(cache.panorama(2, 0.0, 16, 8), Error);
  EXPECT_THROW(cache.panorama(-1, 0.0, 16, 8), Error);
  EXPECT_THROW(cache.panorama(0, 0.0, 0, 8), Error);
  PanoramaCacheConfig zero;
  zero.capacity_bytes = 0;
  EXPECT_THROW(PanoramaCache(renderer(b), b, zero), Error);
  EXPECT_THROW(PanoramaCache(nullptr, b), Error);
}

}  // namespace
}  // namespace toponav::sim
