#pragma once
/// @file
/// @brief Pairs of viewpoints for the same-room classifier: balanced same-room / different-room
/// pairs of a building, for training and for the evaluation protocol of issue 6 (both cameras on
/// the same floor, within 10 m of each other).
#include <cstdint>
#include <vector>

#include "models/same_room.h"
#include "sim/building.h"

namespace toponav::engine {

inline constexpr double kPairRange = 10.0;  //!< m: evaluation pairs are at most this far apart

/// @brief Floor index of a viewpoint: its region's floor (-1 when unknown).
int viewpoint_floor(const sim::Building& b, int vp);

/// @brief How pairs are drawn from one building.
struct PairSampling {
  int per_class = 300;      //!< same-room pairs (and as many different-room pairs) at most
  double far_share = 0.0;   //!< share of the different-room pairs drawn from anywhere in the
                            //!< building (other floors, farther than kPairRange) rather than near
};

/// @brief Balanced pairs over `viewpoints` (indices of labelled, included viewpoints). Near pairs
/// are on the same floor within kPairRange; same-room pairs always are. Returns pairs of
/// positions in `viewpoints`. Equal numbers of both labels: min(per_class, available).
std::vector<models::LabelledPair> sample_pairs(const sim::Building& b, const std::vector<int>& viewpoints,
                                               const PairSampling& s, uint64_t seed);

/// @brief Included viewpoints with a region label, in index order.
std::vector<int> labelled_viewpoints(const sim::Building& b);

}  // namespace toponav::engine
