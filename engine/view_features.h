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
///
/// A fine row (a view model trained with `train view --fine`) appends [narrow pool of the upper
/// rows, narrow pool of the lower rows] of the classifier's map of the stage before the last
/// (twice the columns: 16 of 22.5° for the shipped classifier), σ = kViewFineSigmaDeg: 4F + 2 +
/// 2F' numbers. A doorway 30° wide is a column or two of it, where the last map blurs it with
/// the wall beside it. Which layout a view model reads is told by its input width.
#include <vector>

#include "engine/room_classifier_input.h"

namespace toponav::engine {

inline constexpr double kViewNarrowSigmaDeg = 20.0;
inline constexpr double kViewWideSigmaDeg = 50.0;
inline constexpr double kViewFineSigmaDeg = 10.0;
inline constexpr double kViewDistanceScale = 5.0;  //!< m

/// @brief Width of a view row for a map of `channels` channels (and a fine map of
/// `fine_channels`; 0: a coarse row).
inline int view_row_dim(int channels, int fine_channels = 0) { return 4 * channels + 2 + 2 * fine_channels; }

/// @brief Heading (radians, MatterSim convention) that column centre `x` of a `cols`-wide map of
/// a heading-0 panorama looks along, in (−π, π].
double column_heading(double x, int cols);

/// @brief Writes the view row of a candidate at absolute `heading` (radians), `elevation`
/// (radians, up positive) and `distance` (m) into `row` (view_row_dim(map.channels) floats).
void view_row(const FeatureMap& map, double heading, double elevation, double distance, float* row);

/// @brief The same, returned.
std::vector<float> view_row(const FeatureMap& map, double heading, double elevation, double distance);

/// @brief A fine row (view_row_dim(map.channels, fine.channels) floats): the coarse row, then the
/// fine map's pools. @throws models::Error on a malformed map.
void view_row(const FeatureMap& map, const FeatureMap& fine, double heading, double elevation, double distance, float* row);

}  // namespace toponav::engine
