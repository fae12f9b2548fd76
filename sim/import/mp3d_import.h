#pragma once
/// @file
/// @brief Reading real Matterport3D navigation metadata and `import-mp3d` (DESIGN.md Conventions).
///
/// Inputs are MatterSim's `<scan>_connectivity.json` files and a `vp2room_label.json` holding
/// many scans. Problems are sim::Error naming the offending file, one line each.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/building.h"

namespace toponav::sim {

/// @brief Receives one-line progress messages (may be empty: no progress).
using ProgressFn = std::function<void(const std::string&)>;

/// @brief Real MP3D files: a connectivity folder and a multi-scan labels file, read on demand.
///
/// Construction parses the labels file once; scans are read and validated one at a time.
class Mp3dSource {
 public:
  /// @brief Parses `labels_file`; checks it has `label_info` and `pano_info` objects.
  Mp3dSource(const std::filesystem::path& connectivity_dir, const std::filesystem::path& labels_file);
  ~Mp3dSource();
  Mp3dSource(Mp3dSource&&) noexcept;
  Mp3dSource& operator=(Mp3dSource&&) noexcept;

  /// @brief Scans of the labels file that have a connectivity file, in the labels file's order.
  std::vector<std::string> available_scans() const;
  /// @brief Where the connectivity file of `scan` is looked for.
  std::filesystem::path connectivity_file(const std::string& scan) const;
  /// @brief Whether the labels file's pano_info holds `scan`.
  bool has_labels(const std::string& scan) const;
  /// @brief The validated navigation graph of a scan. Viewpoints labelled "-" (MP3D's "no
  /// label") or with a negative region_index belong to no region (region_index -1, code 0).
  NavGraph read_scan(const std::string& scan) const;
  /// @brief Validates a scan and writes it as a building folder `dir` (created): the
  /// connectivity file byte for byte, and the labels file's `label_info` and this scan's
  /// `pano_info` entries as they are (same JSON values and key order, re-serialised).
  NavGraph copy_scan(const std::string& scan, const std::filesystem::path& dir) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @brief Inputs of `toponav import-mp3d`.
struct Mp3dImportConfig {
  std::filesystem::path connectivity_dir;  //!< folder of <scan>_connectivity.json
  std::filesystem::path labels_file;       //!< vp2room_label.json (MP3D schema, many scans)
  std::filesystem::path scans_file;        //!< one scan id per line; empty = every available scan
  std::filesystem::path out_dir;           //!< ends up holding exactly one <scan>/ per scan
};

/// @brief What an import did.
struct Mp3dImportResult {
  std::vector<std::string> scans;     //!< imported scan ids, in order
  std::vector<std::string> warnings;  //!< one line each, e.g. a disconnected scan
};

/// @brief Imports scans into `out_dir` atomically: all scans are written into a temp dir next
/// to it, which then replaces `out_dir`. On error nothing is left at `out_dir` (an existing one
/// is untouched) and the temp dir is removed.
Mp3dImportResult import_mp3d(const Mp3dImportConfig& config, const ProgressFn& progress = {});

/// @brief Scan ids of a file with one id per line (surrounding whitespace and blank lines
/// ignored). Throws on a missing file, an empty list, duplicates or ids unfit as folder names.
std::vector<std::string> read_scan_list(const std::filesystem::path& file);

/// @brief One-line warnings about a graph: included viewpoints not all connected, rooms not all
/// connected. Imported buildings may be disconnected; this is not an error.
std::vector<std::string> connectivity_warnings(const NavGraph& nav);

}  // namespace toponav::sim
