#include "models/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <immintrin.h>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace toponav::models {
namespace {

int default_threads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }
std::atomic<int> g_threads{0};

/// True on a thread while it runs a parallel_for body: a nested call runs serially there.
thread_local bool t_inside = false;

/// Worker threads that live for the whole program. A training step calls parallel_for about a
/// hundred times; starting and ending threads for each call cost more than the work of the small
/// ones (perf: thread creation and the kernel's stack release under every step; docs/benchmarks.md,
/// "Thread pool"). One job runs at a time; a caller that finds the pool busy (several threads of
/// an `eval` run calling in at once) runs its loop itself, with the same results.
class Pool {
 public:
  static Pool& get() {
    // never destroyed: a parallel_for during static destruction at exit (or a worker seeing the
    // stop flag before its last job) must not meet a dead pool; the OS reclaims the threads
    static Pool& pool = *new Pool;
    return pool;
  }

  /// Runs body over [0, n) with `threads` participants (the caller one of them). False, without
  /// running anything, when another job holds the pool.
  bool run(int n, int threads, const std::function<void(int)>& body) {
    std::unique_lock<std::mutex> job(job_mu_, std::try_to_lock);
    if (!job.owns_lock()) return false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      try {
        while (static_cast<int>(workers_.size()) < threads - 1) {
          const int index = static_cast<int>(workers_.size());
          workers_.emplace_back([this, index] { work(index); });
        }
      } catch (const std::system_error&) {  // no more threads: go on with the workers there are
      }
      body_ = &body;
      n_ = n;
      helpers_ = std::min(threads - 1, static_cast<int>(workers_.size()));
      pending_ = helpers_;
      next_ = 0;
      failed_at_ = n;
      failure_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();  // a syscall only when a worker sleeps
    drain();
    spin([this] { return pending_.load(std::memory_order_acquire) == 0; });
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, [this] { return pending_ == 0; });
    body_ = nullptr;
    if (failure_) std::rethrow_exception(failure_);
    return true;
  }

 private:
  void drain() {
    t_inside = true;
    for (int i = next_++; i < n_; i = next_++) {
      try {
        (*body_)(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu_);
        if (i < failed_at_) failed_at_ = i, failure_ = std::current_exception();
      }
    }
    t_inside = false;
  }

  /// Waits a few microseconds for `ready` before the caller blocks: the jobs of a training step
  /// follow each other closely, and a futex sleep and wake costs more than a short job.
  template <class F>
  static bool spin(F ready) {
    for (int i = 0; i < 4000; ++i) {
      if (ready()) return true;
      _mm_pause();
    }
    return false;
  }

  void work(int index) {
    std::uint64_t seen = 0;
    for (;;) {
      spin([&] { return generation_.load(std::memory_order_acquire) != seen; });
      {
        std::unique_lock<std::mutex> lock(mu_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        if (index >= helpers_) continue;  // this job asked for fewer threads
      }
      drain();
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(mu_);
        done_.notify_one();
      }
    }
  }

  std::mutex job_mu_;  // held by the caller for the whole of one job
  std::mutex mu_;      // guards everything below
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  std::atomic<std::uint64_t> generation_{0};
  const std::function<void(int)>* body_ = nullptr;
  int n_ = 0, helpers_ = 0, failed_at_ = 0;
  std::atomic<int> pending_{0};
  std::atomic<int> next_{0};
  std::exception_ptr failure_;
  bool stop_ = false;
};

}  // namespace

int num_threads() {
  const int n = g_threads.load();
  return n > 0 ? n : default_threads();
}

void set_num_threads(int n) { g_threads = std::max(0, n); }

void parallel_for(int n, const std::function<void(int)>& body) {
  const int threads = std::min(num_threads(), n);
  if (threads <= 1 || t_inside || !Pool::get().run(n, threads, body)) {
    for (int i = 0; i < n; ++i) body(i);
  }
}

}  // namespace toponav::models
