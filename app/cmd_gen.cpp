// toponav gen: procedural buildings, one folder each, written atomically.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "core/atomic_file.h"
#include "app/resources.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/procgen/generator.h"

namespace toponav::app {
namespace fs = std::filesystem;

int cmd_gen(const GenArgs& a) {
  const int count = a.count > 0 ? a.count : sim::default_split_count(a.split);
  const fs::path out = toponav::check_output_folder(a.out, {sim::kBuildingFolderEntry}, a.force);
  // Before anything is written: without the catalogue the buildings would differ under the same ids.
  const std::shared_ptr<const sim::FurnitureLibrary> furniture = load_furniture_library();
  // Build everything in a staging folder beside OUT, then move each building in: OUT only ever
  // holds complete building folders. The staging folder is never committed as a whole: its
  // destructor removes it (emptied, or whatever is left when something throws).
  const toponav::StagingDir stage(out);
  const fs::path& staging = stage.path();
  std::vector<std::string> ids(count);
  std::atomic<int> next{0}, done{0};
  std::mutex mu;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = ::isatty(2);  // a progress line only on a terminal; logs get the summary
  auto worker = [&] {
    for (int k = next++; k < count; k = next++) {
      try {
        const sim::Building b = sim::generate_building(a.split, a.seed, k, *furniture);
        sim::write_building(b, staging / b.id);
        ids[k] = b.id;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        if (error.empty()) error = e.what();
      }
      const int d = ++done;
      if (!a.quiet && tty) {
        std::lock_guard<std::mutex> lock(mu);
        std::fprintf(stderr, "\rgen: %d/%d buildings", d, count);
      }
    }
  };
  const unsigned threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!error.empty()) throw sim::Error("gen", error);
  if (fs::exists(out) && !fs::is_directory(out)) fs::remove(out);  // a file the user gave up with --force
  fs::create_directories(out);
  for (const std::string& id : ids) sim::commit_dir(staging / id, out / id);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.quiet) std::fprintf(stderr, "%sgen: %d %s buildings in %.1f s -> %s\n", tty ? "\r" : "", count, a.split.c_str(), secs, out.string().c_str());
  return 0;
}

}  // namespace toponav::app
