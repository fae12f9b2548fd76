#pragma once
/// @file
/// @brief The error policy of sim/: checked exceptions at I/O edges, one line each.
#include <stdexcept>
#include <string>

namespace toponav::sim {

/// @brief A user-facing error: names the file (or input) and the problem in one line.
class Error : public std::runtime_error {
 public:
  Error(const std::string& where, const std::string& problem)
      : std::runtime_error(where.empty() ? problem : where + ": " + problem) {}
};

}  // namespace toponav::sim
