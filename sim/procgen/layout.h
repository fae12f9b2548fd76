#pragma once
/// @file
/// @brief A building's plan: rectangular rooms per floor, openings between them, stair flights.
/// The generator writes a Layout; geometry_builder turns it into a mesh; navigability places
/// viewpoints on it and links them by ray casting the mesh.
#include <string>
#include <vector>

#include "sim/building.h"

namespace toponav::sim {

/// @brief A plan rectangle, metres.
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  double cx() const { return 0.5 * (x0 + x1); }
  double cy() const { return 0.5 * (y0 + y1); }
};

/// @brief A room (one region) of the plan.
struct LayoutRoom {
  int index = 0;           //!< region index (= position in Layout::rooms)
  char code = kOtherRoomCode;  //!< MP3D code
  int floor = 0;           //!< lowest floor it stands on
  int top_floor = 0;       //!< highest floor it spans (stairs span two)
  Rect rect;               //!< outer rectangle; walls lie inside it (half a wall each side)
  bool outdoor = false;    //!< porch / balcony: no ceiling, railings on exterior sides
};

/// @brief Height of every door (and of window tops, which line up with them) above its floor, m.
inline constexpr double kDoorHeight = 2.1;

/// @brief An opening in the wall shared by two rooms (or one room and the outside).
struct Opening {
  enum Kind { kDoor, kPassage, kWindow };
  Kind kind = kDoor;
  int room_a = -1, room_b = -1;  //!< room_b = -1: exterior wall (windows, outdoor doors)
  int axis = 0;        //!< 0: wall plane x = coord (runs along y); 1: wall plane y = coord
  double coord = 0;    //!< plane position, m
  double s0 = 0, s1 = 0;  //!< extent along the wall, m
  double z0 = 0, z1 = kDoorHeight;  //!< world heights of the opening, m
};

/// @brief Where in a wall an opening is (the first four fields of an Opening's place).
struct WallSpan {
  int axis = 0;           //!< 0: wall plane x = coord (runs along y); 1: wall plane y = coord
  double coord = 0;       //!< plane position, m
  double s0 = 0, s1 = 0;  //!< extent along the wall, m
};

/// @brief A straight stair flight inside a stair room, rising along +x (x_end > x_start) or -x.
struct StairFlight {
  int room = -1;        //!< the room holding the bottom of the flight
  int upper_room = -1;  //!< room of the upper half (== room when not split)
  double split_x = 0;   //!< x of the boundary between room and upper_room (when they differ), m
  double x_start = 0;   //!< x where the first tread begins (bottom), m
  double x_end = 0;     //!< x where the last tread ends and the top landing begins, m
  double landing_end = 0;  //!< x where the top landing ends, m
  double y0 = 0, y1 = 0;  //!< flight width, m
  double z_bottom = 0, z_top = 0;  //!< floor heights it joins, m
  int steps = 17;

  double dir() const { return x_end >= x_start ? 1.0 : -1.0; }
  /// @brief The room holding a point of the flight at x.
  int room_at(double x) const {
    return (upper_room != room && (x - split_x) * dir() >= 0) ? upper_room : room;
  }
};

/// @brief The whole plan.
struct Layout {
  std::string id;
  int num_floors = 1;
  double storey = 3.0;       //!< floor-to-floor height, m
  double ceiling = 2.7;      //!< ceiling height above its floor, m
  double wall = 0.1;         //!< wall thickness, m
  std::vector<LayoutRoom> rooms;
  std::vector<Opening> openings;
  std::vector<StairFlight> flights;
  std::vector<Object> objects;  //!< furniture boxes with class and region

  double floor_z(int f) const { return f * storey; }
};

/// @brief Appends a room (its index is the next region index) and returns that index.
/// `top_floor` < 0: the room stands on `floor` only. Porches, balconies and the outdoors are
/// marked outdoor (no ceiling).
int add_room(Layout& L, char code, int floor, const Rect& rect, int top_floor = -1);

/// @brief Appends an opening of `kind` between rooms `room_a` and `room_b` (-1: the outside) at
/// `at`, from world height z0 to z1, m.
void add_opening(Layout& L, Opening::Kind kind, int room_a, int room_b, const WallSpan& at, double z0, double z1);

/// @brief Appends a door from the floor at world height `z_floor` up to kDoorHeight above it.
void add_door(Layout& L, int room_a, int room_b, const WallSpan& at, double z_floor);

}  // namespace toponav::sim

namespace toponav::sim {

/// @brief One side of a room rectangle: 0 = x0 (west), 1 = x1 (east), 2 = y0 (south), 3 = y1 (north).
struct RoomSide {
  int axis;       //!< 0: wall plane x = coord; 1: wall plane y = coord
  double coord;   //!< m
  double s0, s1;  //!< extent along the wall, m
  int inward;     //!< +1 or -1: direction of the room interior along the plane's normal axis
};
RoomSide room_side(const LayoutRoom& r, int side);

/// @brief Parts of a room side not shared with another room of an overlapping floor span:
/// the exterior wall pieces, as [s0, s1] intervals.
std::vector<std::pair<double, double>> exterior_intervals(const Layout& L, int room, int side);

/// @brief True when opening `o` lies on side `side` of room `room`.
bool opening_on_side(const Opening& o, const Layout& L, int room, int side);

}  // namespace toponav::sim
