// keep_freed_memory: a freed multi-MB block is reused, not unmapped and faulted in again.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstring>

#include "models/allocator.h"

namespace {

long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// Allocates, touches every page of and frees a block of `bytes`; returns the page faults it took.
long faults_of_one_block(size_t bytes) {
  const long before = minor_faults();
  char* volatile block = new char[bytes];  // volatile: the compiler may not elide the block
  std::memset(block, 1, bytes);
  asm volatile("" : : "r"(block) : "memory");
  delete[] block;
  return minor_faults() - before;
}

TEST(Allocator, FreedBlocksAreReusedWithoutPageFaults) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "glibc only";
#endif
#if defined(__SANITIZE_ADDRESS__)  // GCC
  GTEST_SKIP() << "AddressSanitizer replaces glibc's allocator (and mallopt): nothing to measure";
#elif defined(__has_feature)  // clang
#if __has_feature(address_sanitizer)
  GTEST_SKIP() << "AddressSanitizer replaces glibc's allocator (and mallopt): nothing to measure";
#endif
#endif
  toponav::models::keep_freed_memory();
  const size_t bytes = 8u << 20;  // 2048 pages of 4 KB: above glibc's default mmap threshold
  // The first use maps fresh pages (the heap grows): proof that the block is really touched.
  EXPECT_GE(faults_of_one_block(bytes), 1000) << "the 8 MB block was not allocated and touched";
  const long again = faults_of_one_block(bytes);
  // Without the setting glibc maps and unmaps the block each time: >= 2048 faults per use.
  EXPECT_LT(again, 256) << "a freed 8 MB block was unmapped and faulted in again";
}

}  // namespace
