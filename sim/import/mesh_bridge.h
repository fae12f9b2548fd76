#pragma once
/// @file
/// @brief Joining chosen viewpoints through candidate floor points, so that whatever the floor
/// connects (by the hop test of link_viewpoints), the viewpoints connect too.
#include <Eigen/Core>
#include <vector>

#include "sim/navigability.h"

namespace toponav::sim {

class RayScene;

/// @brief A set of chosen points that no other chosen point can reach, and the candidates it reaches.
struct Isolated {
  std::vector<int> chosen;  //!< indices into the candidates
  std::vector<int> reach;   //!< every candidate reachable from them (their candidate component)
};

/// @brief Adds candidates to `chosen` until the chosen ones connect wherever the candidates
/// do: from the smallest component, a fewest-hop path through candidates to another one.
/// @param floor candidate floor points (z = the floor); cameras stand cfg.camera_height above
/// @param chosen indices into `floor`; extended in place
/// @param isolated receives the components that stay apart
/// @return the number of candidates added
int bridge_viewpoints(const RayScene& scene, const std::vector<Eigen::Vector3d>& floor,
                      const NavConfig& cfg, std::vector<int>& chosen, std::vector<Isolated>& isolated);

}  // namespace toponav::sim
