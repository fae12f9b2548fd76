#pragma once
/// @file
/// @brief Layout statistics of room graphs pooled over buildings, and generated-vs-real comparison.
///
/// Counting follows DESIGN.md: per room, pooled over buildings; adjacency over unordered type
/// pairs of room-graph edges; degree over all rooms, isolated ones included.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/import/mp3d_import.h"
#include "sim/room_graph.h"

namespace toponav::sim {

/// @brief Counts keyed by a code ("k") or an unordered code pair ("d-k").
using CountMap = std::map<std::string, int64_t>;

inline constexpr int kLayoutStatsVersion = 1;

/// @brief Aggregate room-graph counts of a set of buildings (no per-building data).
struct LayoutStats {
  std::string source;          //!< what was counted, e.g. "Matterport3D train scans"
  int64_t buildings = 0;
  int64_t rooms = 0;           //!< room-graph nodes, all buildings
  int64_t edges = 0;           //!< room-graph edges, all buildings
  CountMap type_counts;        //!< rooms per code
  CountMap pair_counts;        //!< edges per unordered code pair (see pair_key)
  std::map<int, int64_t> rooms_histogram;   //!< rooms in a building → number of buildings
  std::map<int, int64_t> degree_histogram;  //!< degree → number of rooms

  /// @brief Adds one building's room graph.
  void add(const RoomGraph& graph);
  /// @brief Mean rooms per building (0 without buildings).
  double mean_rooms() const;
  /// @brief Mean room degree over all rooms, isolated included (0 without rooms).
  double mean_degree() const;
};

/// @brief Key of an unordered code pair: both codes in MP3D's table order, e.g. "b-h", "z-B".
std::string pair_key(char a, char b);

/// @brief Total variation distance ½·Σ|p−q| of two count maps, each normalised to sum 1.
/// An empty map counts as the zero distribution (distance 1 to any non-empty one, 0 to empty).
double total_variation(const CountMap& a, const CountMap& b);

/// @brief Writes stats as JSON (atomically: a temp file, then rename).
void save_layout_stats(const LayoutStats& stats, const std::filesystem::path& file);
/// @brief Reads stats written by save_layout_stats; throws sim::Error on a bad file.
LayoutStats load_layout_stats(const std::filesystem::path& file);

/// @brief Stats of a folder of building folders DIR/<id>/ (sim::load_nav_graph each).
LayoutStats stats_of_buildings(const std::filesystem::path& dir, const ProgressFn& progress = {});

/// @brief Stats of the real MP3D train scans: MP3D_DIR/scenes_train.txt,
/// MP3D_DIR/connectivity/<scan>_connectivity.json, MP3D_DIR/vp2room_label.trainval.json.
LayoutStats mp3d_reference_stats(const std::filesystem::path& mp3d_dir, const ProgressFn& progress = {});

/// @brief One row of a side-by-side table: a code or pair with both shares.
struct ShareRow {
  std::string key;
  double generated_pct = 0.0;  //!< % of generated rooms (types) or edges (pairs)
  double reference_pct = 0.0;  //!< % of reference rooms or edges
};

/// @brief Generated vs reference statistics, with distances.
struct LayoutComparison {
  LayoutStats generated;
  LayoutStats reference;
  double tv_types = 0.0;         //!< total variation of room-type frequencies
  double tv_pairs = 0.0;         //!< total variation of adjacent type-pair frequencies
  double rooms_rel_diff = 0.0;   //!< (generated − reference) / reference mean rooms per building
  double degree_rel_diff = 0.0;  //!< (generated − reference) / reference mean degree
  std::vector<ShareRow> types;   //!< every code present in either, by reference share
  std::vector<ShareRow> pairs;   //!< every pair present in either, by larger share
};

/// @brief Compares two stats.
LayoutComparison compare_layouts(const LayoutStats& generated, const LayoutStats& reference);
/// @brief Printable table: means with relative differences, TV distances, per-code shares and
/// the `top_pairs` most frequent adjacent pairs.
std::string format_comparison(const LayoutComparison& comparison, int top_pairs = 25);
/// @brief Writes the comparison as JSON (atomically).
void save_comparison_json(const LayoutComparison& comparison, const std::filesystem::path& file);

}  // namespace toponav::sim
