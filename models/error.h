#pragma once
/// @file
/// @brief The error policy of models/: checked exceptions at I/O edges (weight files), one line each.
#include <stdexcept>
#include <string>

namespace toponav::models {

/// @brief A user-facing error: names the file (or input) and exactly what is wrong, in one line.
class Error : public std::runtime_error {
 public:
  Error(const std::string& where, const std::string& problem)
      : std::runtime_error(where.empty() ? problem : where + ": " + problem) {}
};

}  // namespace toponav::models
