#pragma once
/// @file
/// @brief The one parser of "WIDTHxHEIGHT" options (pano, train perception, eval-colour).
#include <string>
#include <tuple>
#include <utility>

#include "sim/error.h"

namespace toponav::app {

/// @brief "128x64" → {128, 64}: decimal digits only, one 'x', nothing else (no sign, space or
/// trailing text); each side 1 .. `max_side`.
/// @throws sim::Error "<flag>: expected WIDTHxHEIGHT, got '<s>'" for the form, "<flag>: each
///   side must be 1..<max_side>, got '<s>'" for the range
inline std::pair<int, int> parse_size_option(const std::string& s, const std::string& flag, int max_side) {
  const auto x = s.find('x');
  const auto digits = [](const std::string& d) {
    return !d.empty() && d.size() <= 9 && d.find_first_not_of("0123456789") == std::string::npos;
  };
  if (x == std::string::npos || !digits(s.substr(0, x)) || !digits(s.substr(x + 1)))
    throw sim::Error(flag, "expected WIDTHxHEIGHT (two whole numbers), got '" + s + "'");
  const int w = std::stoi(s.substr(0, x)), h = std::stoi(s.substr(x + 1));
  if (w < 1 || h < 1 || w > max_side || h > max_side)
    throw sim::Error(flag, "each side must be 1.." + std::to_string(max_side) + ", got '" + s + "'");
  return {w, h};
}

}  // namespace toponav::app
