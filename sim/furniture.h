#pragma once
/// @file
/// @brief Furnishing a plan: windows in exterior walls and furniture boxes per room type.
#include <string>
#include <vector>

#include "sim/layout.h"
#include "sim/rng.h"

namespace toponav::sim {

/// @brief A furniture class a room type may hold; sizes are metres (width along the wall).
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
const RoomFurniture& room_furniture(char code);

/// @brief Adds windows (1–2 per exterior wall piece of indoor rooms) to L.openings.
void add_windows(Layout& L, Rng& rng);

/// @brief Places furniture boxes in every room: inside its walls, not overlapping each other,
/// clear of the floor in front of its doors. Fills L.objects (ids 0..n-1).
void place_furniture(Layout& L, Rng& rng);

/// @brief Floor areas kept clear in a room: in front of each door or passage, m.
std::vector<Rect> door_clearances(const Layout& L, int room, double depth = 1.1);

}  // namespace toponav::sim
