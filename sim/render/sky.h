#pragma once
/// @file
/// @brief What a ray that leaves the building sees: a sky gradient with a sun disc and clouds
/// above the horizon, a hazy ground plane below it (so windows are not uniformly blue).
#include <Eigen/Core>

namespace toponav::sim {

/// @brief Parameters of the sky (colours are sRGB in 0..1, as they are written to the image).
struct SkyParams {
  Eigen::Vector3f horizon{0.80f, 0.88f, 0.96f};  //!< sRGB at elevation 0
  Eigen::Vector3f zenith{0.45f, 0.65f, 0.92f};   //!< sRGB straight up
  Eigen::Vector3f ground{0.42f, 0.50f, 0.30f};   //!< sRGB of the grass plane below the horizon
  Eigen::Vector3f sun{0.35f, -0.55f, 0.76f};     //!< unit, towards the sun
  float clouds = 0.6f;                           //!< cloud cover 0..1 (0 = clear)
  float ground_z = 0.0f;                         //!< height of the ground plane, m
};

/// @brief sRGB colour (0..1) seen along unit direction `dir` from `origin` when the ray hits
/// nothing. Deterministic; looking straight up gives exactly `zenith`.
Eigen::Vector3f sky_colour(const Eigen::Vector3f& dir, const Eigen::Vector3f& origin, const SkyParams& sky);

}  // namespace toponav::sim
