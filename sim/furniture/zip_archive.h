#pragma once
/// @file
/// @brief Read-only access to a zip file (a Sweet Home 3D .sh3f catalogue); libzip stays in the .cpp.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace toponav::sim {

/// @brief An open zip archive. Not thread-safe: one thread reads it at a time.
class ZipArchive {
 public:
  /// @throws Error naming the file when it cannot be opened as a zip
  explicit ZipArchive(const std::filesystem::path& file);
  ~ZipArchive();
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;

  /// @brief Entry names in the archive's order (folders end with '/').
  const std::vector<std::string>& names() const { return names_; }
  bool contains(const std::string& name) const;
  /// @brief The bytes of an entry. @throws Error when absent or unreadable
  std::string read(const std::string& name) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
  std::vector<std::string> names_;
};

}  // namespace toponav::sim
