#pragma once
/// @file
/// @brief The project's one error type: a user-facing, one-line message that names the file (or
/// input) and the problem. Every module throws it at its I/O edges (sim::Error and models::Error
/// are this type under the module's name); the CLI prints what() and exits non-zero.
#include <stdexcept>
#include <string>

namespace toponav {

class Error : public std::runtime_error {
 public:
  Error(const std::string& where, const std::string& problem)
      : std::runtime_error(where.empty() ? problem : where + ": " + problem) {}
};

}  // namespace toponav
