#pragma once
/// @file
/// @brief What the view model sees of the view towards a candidate: the room classifier's last
/// feature map of the current (world-aligned) panorama, pooled around the candidate's heading,
/// plus the hop's distance and elevation. All of it is observed at the current viewpoint; the
/// candidate's own panorama is not (docs/perception.md, "Views towards candidates").
///
/// A row is [narrow pool of the upper rows, narrow pool of the lower rows, wide pool of all rows,
/// mean of the whole map, distance / kViewDistanceScale (clamped to 2), elevation (rad)]: 4F + 2
/// numbers. A pool weights column j by exp(−Δ²/2σ²), Δ the angle between the column's centre
/// heading and the candidate's (round the seam), normalised; σ = kViewNarrowSigmaDeg or
/// kViewWideSigmaDeg. The narrow pools see the doorway a candidate lies behind, the wide pool its
/// surroundings, the mean the room the agent stands in.
#include <vector>

#include "engine/room_classifier_input.h"

namespace toponav::engine {

inline constexpr double kViewNarrowSigmaDeg = 20.0;
inline constexpr double kViewWideSigmaDeg = 50.0;
inline constexpr double kViewDistanceScale = 5.0;  //!< m

/// @brief Width of a view row for a map of `channels` channels.
inline int view_row_dim(int channels) { return 4 * channels + 2; }

/// @brief Heading (radians, MatterSim convention) that column centre `x` of a `cols`-wide map of
/// a heading-0 panorama looks along, in (−π, π].
double column_heading(double x, int cols);

/// @brief Writes the view row of a candidate at absolute `heading` (radians), `elevation`
/// (radians, up positive) and `distance` (m) into `row` (view_row_dim(map.channels) floats).
void view_row(const FeatureMap& map, double heading, double elevation, double distance, float* row);

/// @brief The same, returned.
std::vector<float> view_row(const FeatureMap& map, double heading, double elevation, double distance);

}  // namespace toponav::engine
