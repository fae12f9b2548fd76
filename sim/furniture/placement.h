#pragma once
/// @file
/// @brief Furnishing a plan: windows in exterior walls and furniture per room type
/// (resources/furniture_classes.json), sized to the catalogue models that draw it.
#include <string>
#include <vector>

#include "sim/procgen/layout.h"
#include "sim/rng.h"

namespace toponav::sim {

class FurnitureLibrary;
struct FurnitureModel;
struct FurnitureTable;

/// @brief A furniture class a room type may hold; sizes are metres (width along the wall) of
/// the class's plain box (objects drawn with a model take the model's catalogue size).
struct FurnitureSpec {
  std::string cls;
  double w, d, h;
  bool against_wall;  //!< placed with its back to a wall; else free-standing near the centre
};

/// @brief The furniture list of a room type: `required` items always, `optional` with p = 0.6.
struct RoomFurniture {
  std::vector<FurnitureSpec> required;
  std::vector<FurnitureSpec> optional;
};
/// @brief The list of a room type in table `t` (empty for unlisted types).
RoomFurniture room_furniture(const FurnitureTable& t, char code);

/// @brief Adds windows (1–2 per exterior wall piece of indoor rooms) to L.openings.
void add_windows(Layout& L, Rng& rng);

/// @brief Places furniture in every room: inside its walls, not overlapping each other, clear of
/// the floor in front of its doors and of the doorway viewpoints. Each item draws one of its
/// class's available model variants and takes its catalogue size, back to the wall for wall
/// items (Object::heading is the direction its front faces); a class without models is its
/// plain box. A required item that does not fit as drawn tries the other variants and the class's
/// fallback ones, smallest first, then the same under tighter clearances (see furniture.cpp).
/// Fills L.objects (ids 0..n-1).
void place_furniture(Layout& L, Rng& rng, const FurnitureLibrary& lib);

/// @brief True when every room holds its type's minimum set (RoomProgram::minimum).
bool has_minimum_furniture(const Layout& L, const FurnitureTable& table);

/// @brief Where each model of `o` goes: world_T_model maps the unit-box model onto its part of
/// the object's box (parts side by side along the width, backs aligned, front facing
/// o.heading). Empty when o is a plain box or one of its models is not in `lib`.
std::vector<std::pair<const FurnitureModel*, Eigen::Affine3f>> object_model_placements(
    const Object& o, const FurnitureLibrary& lib);

/// @brief Floor areas kept clear in a room: in front of each door or passage, m.
std::vector<Rect> door_clearances(const Layout& L, int room, double depth = 1.1);

}  // namespace toponav::sim
