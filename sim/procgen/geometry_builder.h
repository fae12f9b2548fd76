#pragma once
/// @file
/// @brief Turns a Layout into geometry: floors, ceilings, walls with openings, stairs, furniture.
#include "sim/building.h"
#include "sim/procgen/layout.h"

namespace toponav::sim {

class FurnitureLibrary;

/// @brief Building with regions, floors, objects and mesh filled; its NavGraph is left empty.
/// Objects naming models of `lib` become instances of those models (TriangleMesh::add_instance),
/// the others plain boxes; the mesh's texture store is lib.textures().
Building build_geometry(const Layout& L, const FurnitureLibrary& lib);

/// @brief Interior box of a layout room (inside its walls, floor to ceiling), m.
Box room_interior_box(const Layout& L, const LayoutRoom& r);

}  // namespace toponav::sim
