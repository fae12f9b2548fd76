// parallel_for on its persistent worker pool: every index once, the lowest failing index's
// exception, nested and concurrent callers (which run serially rather than wait), thread changes.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "models/parallel.h"

namespace tpm = toponav::models;

namespace {

struct Threads {  // restores the default thread count after a test
  explicit Threads(int n) { tpm::set_num_threads(n); }
  ~Threads() { tpm::set_num_threads(0); }
};

TEST(ParallelFor, EveryIndexRunsExactlyOnceOverManyJobs) {
  for (int threads : {1, 2, 3, 8}) {
    Threads t(threads);
    for (int job = 0; job < 200; ++job) {  // many short jobs reuse the same workers
      const int n = 1 + job % 37;
      std::vector<std::atomic<int>> hits(static_cast<size_t>(n));
      tpm::parallel_for(n, [&](int i) { hits[static_cast<size_t>(i)]++; });
      for (int i = 0; i < n; ++i) ASSERT_EQ(hits[static_cast<size_t>(i)].load(), 1) << threads << " threads, job " << job;
    }
  }
}

TEST(ParallelFor, RethrowsTheLowestFailingIndexAfterAllFinish) {
  Threads t(4);
  std::atomic<int> ran{0};
  try {
    tpm::parallel_for(100, [&](int i) {
      ran++;
      if (i == 17 || i == 60 || i == 99) throw std::runtime_error(std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "17");
  }
  EXPECT_EQ(ran.load(), 100);
  // the pool still works after a failure
  std::atomic<int> sum{0};
  tpm::parallel_for(10, [&](int i) { sum += i; });
  EXPECT_EQ(sum.load(), 45);
}

TEST(ParallelFor, NestedCallsRunWithoutDeadlock) {
  Threads t(2);
  std::vector<std::atomic<int>> hits(64);
  tpm::parallel_for(8, [&](int i) { tpm::parallel_for(8, [&](int j) { hits[static_cast<size_t>(i * 8 + j)]++; }); });
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(ParallelFor, ConcurrentCallersAllFinishWithTheirOwnResults) {
  Threads t(2);
  constexpr int kCallers = 4, kN = 500;
  std::vector<std::vector<int>> out(kCallers, std::vector<int>(kN, 0));
  std::vector<std::thread> callers;
  for (int c = 0; c < kCallers; ++c)
    callers.emplace_back([&, c] {
      for (int round = 0; round < 50; ++round)
        tpm::parallel_for(kN, [&](int i) { out[static_cast<size_t>(c)][static_cast<size_t>(i)] += i + c; });
    });
  for (auto& th : callers) th.join();
  for (int c = 0; c < kCallers; ++c)
    for (int i = 0; i < kN; ++i) ASSERT_EQ(out[static_cast<size_t>(c)][static_cast<size_t>(i)], 50 * (i + c));
}

}  // namespace
