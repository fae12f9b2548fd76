#pragma once
/// @file
/// @brief toponav's own binary records (weight files, furniture model caches, eval's result
/// spill): values appended in the machine's byte order, and read back with every read checked
/// against the end of the data, a short one an Error naming the input.
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.h"

namespace toponav {

/// @brief Appends the bytes of a trivially copyable value.
template <class T>
void put_bytes(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

/// @brief Appends a string as a u32 length, then its bytes (ByteReader::str reads it).
inline void put_string(std::string& out, const std::string& s) {
  put_bytes(out, static_cast<uint32_t>(s.size()));
  out += s;
}

/// @brief Reads `bytes`[begin, end) front to back.
class ByteReader {
 public:
  /// @brief The problem a short read reports, given the offset where it starts.
  using ShortRead = std::string (*)(size_t at);
  /// @param where names the input in errors (a file path); must outlive the reader
  ByteReader(const std::string& bytes, size_t begin, size_t end, const std::string& where, ShortRead short_read)
      : bytes_(bytes), at_(begin), end_(end < bytes.size() ? end : bytes.size()), where_(where), short_read_(short_read) {}

  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  /// @brief A string written by put_string.
  std::string str() {
    const auto n = get<uint32_t>();
    need(n);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  /// @brief A u32 count of items of `item_bytes` each, checked to fit in what is left, so a
  /// corrupt count cannot ask for a huge allocation.
  uint32_t count(size_t item_bytes) {
    const auto n = get<uint32_t>();
    need(static_cast<size_t>(n) * item_bytes);
    return n;
  }
  /// @throws Error(where, short_read(at)) unless `n` more bytes are left
  void need(size_t n) const {
    if (end_ - at_ < n) throw Error(where_, short_read_(at_));
  }
  /// @brief The next `n` bytes (checked), consumed.
  const char* take(size_t n) {
    need(n);
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  size_t at() const { return at_; }
  size_t left() const { return end_ - at_; }
  /// @brief Moves the end nearer (e.g. before a trailing checksum); never past the data.
  void set_end(size_t end) { end_ = end < at_ ? at_ : (end < bytes_.size() ? end : bytes_.size()); }

 private:
  const std::string& bytes_;
  size_t at_, end_;
  const std::string& where_;
  ShortRead short_read_;
};

}  // namespace toponav
