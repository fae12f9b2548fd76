#pragma once
/// @file
/// @brief Reading and writing building directories (formats: DESIGN.md Conventions).
///
/// Errors are sim::Error with the offending file's path and the problem in one line.
#include <filesystem>
#include <string>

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

/// @brief Replaces `final_dir` by `tmp_dir` (rename; the old one removed after).
void commit_dir(const std::filesystem::path& tmp_dir, const std::filesystem::path& final_dir);
/// @brief A fresh temp dir next to `final_dir` (same filesystem, so rename is atomic).
std::filesystem::path make_temp_dir_for(const std::filesystem::path& final_dir);

}  // namespace toponav::sim
