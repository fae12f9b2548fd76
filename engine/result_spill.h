#pragma once
/// @file
/// @brief Finished results.json entries kept on disk while a run goes on, so that `eval` holds
/// none of their trajectories (most of an entry's bytes) in memory: each entry is appended when
/// it ends, in whatever order the threads finish, and read back by its number when the results
/// file is written in file order. The spill file is the run's own scratch (in its staging
/// folder) and is removed before the folder is committed.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <vector>

#include "engine/results_io.h"

namespace toponav::engine {

class ResultSpill {
 public:
  /// @brief Creates (truncates) `file`. @throws sim::Error naming it when it cannot be written
  ResultSpill(std::filesystem::path file, size_t slots);
  ~ResultSpill();
  ResultSpill(const ResultSpill&) = delete;
  ResultSpill& operator=(const ResultSpill&) = delete;

  /// @brief Stores entry `slot` (any thread; each slot once). @throws sim::Error on a failed write
  void put(size_t slot, const ResultEntry& entry);
  /// @brief Entry `slot` as stored, bit for bit (doubles included). Not thread-safe.
  /// @throws sim::Error on a slot never put or a failed read
  ResultEntry get(size_t slot) const;
  /// @brief Closes and deletes the file (also done by the destructor).
  void remove();

  const std::filesystem::path& file() const { return file_; }

 private:
  struct Record {
    uint64_t offset = 0, size = 0;
    bool set = false;
  };
  std::filesystem::path file_;
  std::FILE* f_ = nullptr;
  uint64_t end_ = 0;
  std::vector<Record> records_;
  mutable std::mutex mu_;
};

}  // namespace toponav::engine
