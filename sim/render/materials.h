#pragma once
/// @file
/// @brief Procedural surface patterns (wood planks, tiles, carpet, slate, decking, plaster) shaded
/// from world-space coordinates, so walls, floors and ceilings need no UVs or image files.
#include <Eigen/Core>
#include <cstdint>

#include "sim/building.h"

namespace toponav::sim {

/// @brief Values of Material::pattern. 0 means "infer from the material's name" (see
/// material_pattern), so meshes written before patterns existed still get them.
enum class Pattern : int {
  kInfer = 0,    //!< choose by name prefix
  kPlain = 1,    //!< the albedo as it is
  kPlaster = 2,  //!< painted plaster: faint low-frequency mottling and grain
  kPlanks = 3,   //!< wooden floor boards with staggered joints and grain
  kTiles = 4,    //!< square ceramic tiles with grout lines
  kCarpet = 5,   //!< fine fibre noise over soft mottling
  kSlate = 6,    //!< staggered stone slabs of varying shade
  kDeck = 7,     //!< wide weathered boards with dark gaps (outdoor)
  kCeiling = 8,  //!< plain but for the per-room tint (a painted ceiling)
};

/// @brief The pattern a material is shaded with: Material::pattern when it names one, else by
/// the generator's name prefixes (paint_ → plaster, floor_oak / floor_walnut / stair_wood →
/// planks, floor_tile → tiles, floor_carpet → carpet, floor_slate → slate, floor_deck → deck,
/// ceiling_ → ceiling); anything else (obj_<class>, imported materials) is plain.
Pattern material_pattern(const Material& m);

/// @brief Per-surface variation of a pattern, so two rooms sharing a material still differ
/// (board direction and width, tile size, a slight tint).
struct PatternVariant {
  uint32_t seed = 0;                   //!< decorrelates boards / tiles between surfaces
  float scale = 1.0f;                  //!< multiplies board widths and tile sizes
  bool rotate = false;                 //!< boards along y instead of x
  Eigen::Vector3f tint{1.0f, 1.0f, 1.0f};  //!< multiplies the albedo
};

/// @brief A variant drawn deterministically from `key` (e.g. a hash of building id and region).
PatternVariant pattern_variant(uint64_t key);

/// @brief The albedo (linear RGB) of a pattern at world point `p` on a surface with unit normal
/// `n`: the pattern is laid out in the plane of the dominant axis of `n` (triplanar by face),
/// in metres, so it keeps its scale on every wall and floor.
Eigen::Vector3f pattern_albedo(Pattern pattern, const Eigen::Vector3f& albedo, const Eigen::Vector3f& p,
                               const Eigen::Vector3f& n, const PatternVariant& variant);

}  // namespace toponav::sim
