#pragma once
/// @file
/// @brief The one bound on the numbers toponav reads. A building spans tens of metres; a
/// coordinate of 1e20 (or 1e39, which overflows a float) reached Embree's asserts, so every
/// coordinate, length and pose translation is finite and within ±kMaxCoordinate metres, and every
/// angle within ±kMaxAngle radians. One constant, so what one reader accepts no other refuses.
namespace toponav::sim {

inline constexpr double kMaxCoordinate = 1e6;  //!< m
inline constexpr double kMaxAngle = 1e6;       //!< radians (degrees for `pano --heading`)

}  // namespace toponav::sim
