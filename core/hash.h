#pragma once
/// @file
/// @brief FNV-1a, toponav's one stable byte hash: the same value on every standard library
/// (std::hash is not), so what it names — pattern variants of a render, a weight file's cache key,
/// a run's digests, a long lock name — is the same everywhere.
#include <cstdint>
#include <string_view>

namespace toponav {

inline constexpr uint64_t kFnv1aOffset = 1469598103934665603ull;

/// @brief `h` (the offset basis by default, or an earlier result to continue from) mixed with `bytes`.
inline uint64_t fnv1a(std::string_view bytes, uint64_t h = kFnv1aOffset) {
  for (const unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace toponav
