#pragma once
/// @file
/// @brief Reading and writing building directories (formats: DESIGN.md Conventions).
///
/// Errors are sim::Error with the offending file's path and the problem in one line.
#include <filesystem>
#include <string>
#include <vector>

#include "core/output_path.h"
#include "sim/building.h"

namespace toponav::sim {

inline constexpr int kBuildingJsonVersion = 1;

/// @brief Reads DIR/connectivity.json and DIR/vp2room_label.json (the building id is DIR's name).
/// Checks: array shape, pose of 16 numbers, matrices of length N, labels name known codes and
/// existing viewpoints, region_index decimal strings.
NavGraph load_nav_graph(const std::filesystem::path& dir, const std::string& building_id);

/// @brief Loads a building directory. building.json and mesh.glb are read when building.json
/// exists (then mesh.glb must exist too); otherwise the building is graph-only.
/// @param load_mesh false skips reading mesh.glb (regions and objects are still read)
/// @param textures set as the mesh's TriangleMesh::textures: where its furniture texture keys
/// resolve (the app's furniture cache); nullptr renders furniture without its image textures
Building load_building(const std::filesystem::path& dir, bool load_mesh = true,
                       std::shared_ptr<TextureStore> textures = nullptr);

/// @brief Writes `building` as DIR (= parent/<id>) atomically: a temp dir next to it, then rename.
/// An existing DIR is replaced only after the new one is complete.
void write_building(const Building& building, const std::filesystem::path& dir);

/// @brief Writes `b.nav` as connectivity.json / vp2room_label.json into an existing folder.
void write_nav_files(const Building& b, const std::filesystem::path& dir);

/// @brief Replaces `final_dir` by `tmp_dir` (toponav::replace_atomically; the old one removed after).
void commit_dir(const std::filesystem::path& tmp_dir, const std::filesystem::path& final_dir);
/// @brief A fresh temp dir next to `final_dir` (toponav::make_temp_dir_beside: same filesystem,
/// so the rename is atomic). Prefer toponav::StagingDir, which also cleans up on failure.
std::filesystem::path make_temp_dir_for(const std::filesystem::path& final_dir);

/// @brief The building folders in `dir` (DIR/<building_id>/), sorted by name: every folder that
/// holds connectivity.json. Hidden entries — toponav's temp and staging folders among them — are
/// never listed, so a leftover of an interrupted write is never loaded as a building.
/// @throws Error "<dir>: not a folder of buildings" or "<dir>: holds no building folders"
std::vector<std::filesystem::path> list_building_folders(const std::filesystem::path& dir);

/// @brief Refuses two building sets that share a building (by id, the folder's name), for inputs
/// meant to be disjoint — training against held-out buildings (`train view --calibrate`,
/// `eval-colour --train/--test`), where a shared building scores the training data as held out.
/// @throws Error "<b_flag>: building ID is also in <a_flag> (A); ..." naming the first shared one
void refuse_shared_buildings(const std::vector<std::filesystem::path>& a, const std::string& a_flag,
                             const std::vector<std::filesystem::path>& b, const std::string& b_flag);

/// @brief What write_building puts in a building directory (import-mesh's --out).
inline const toponav::OutputLayout kBuildingDirLayout{
    {"connectivity.json"}, {"vp2room_label.json"}, {"building.json"}, {"mesh.glb"}};

/// @brief What `gen` and `import-mp3d` write into their --out: building folders only, each
/// holding only what write_building writes.
inline const toponav::OutputEntry kBuildingFolderEntry =
    toponav::OutputEntry::folder_of("*", kBuildingDirLayout, "connectivity.json");

}  // namespace toponav::sim
