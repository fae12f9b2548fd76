#pragma once
/// @file
/// @brief The furniture table (resources/furniture_classes.json): which classes each room type
/// holds and which catalogue models draw each class.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace toponav::sim {

/// @brief A furniture class (an object-goal class, e.g. "bed").
struct FurnitureClass {
  std::string name;
  bool against_wall = true;  //!< back to a wall; else free-standing near the room's centre
  Eigen::Vector3d box{1.0, 0.5, 1.0};  //!< width (along the wall), depth, height, m: the plain box
                                       //!< drawn when none of its models is available
  /// Ways to draw it: each a list of catalogue ids placed side by side along the width (one id =
  /// one model; a kitchen counter is a row of cabinets).
  std::vector<std::vector<std::string>> variants;
  /// Compact variants (a cot for a bed) tried only when a required item fits nowhere otherwise.
  std::vector<std::vector<std::string>> fallback;
};

/// @brief The classes of a room type: `required` always tried first, `optional` each with
/// probability 0.6 (a class may appear more than once), and the `minimum` set a room must end up
/// with: groups of alternatives, each satisfied by any of its classes ("a bathroom has a toilet
/// or a tub or a sink"). Without an explicit minimum every required class is its own group.
struct RoomProgram {
  std::vector<std::string> required;
  std::vector<std::string> optional;
  std::vector<std::vector<std::string>> minimum;
};

/// @brief The whole table.
struct FurnitureTable {
  std::map<std::string, FurnitureClass> classes;
  std::map<char, RoomProgram> rooms;

  /// @brief The class named `name`. @throws Error when unknown
  const FurnitureClass& get_class(const std::string& name) const;
  /// @brief The program of a room type; empty for types the table does not list.
  const RoomProgram& room(char code) const;
  /// @brief Every catalogue id the table names, sorted, without duplicates.
  std::vector<std::string> model_ids() const;
};

/// @brief Parses a furniture table. Checks: version 1, room codes are MP3D codes, every class a
/// room names exists, boxes of three positive numbers, variants non-empty lists of strings.
/// @throws Error naming the file
FurnitureTable load_furniture_table(const std::filesystem::path& file);

}  // namespace toponav::sim
