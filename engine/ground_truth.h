#pragma once
/// @file
/// @brief The answer key of one building, behind one named handle. Learned modules and the
/// heuristic navigator never receive it: their interfaces take what the agent observed
/// (sim::Observation, its own scene graph and map; engine/perception.h, prediction.h,
/// navigator.h). Only the oracle slots (P*, P~, G*), the teacher and the StepRecord's `truth`
/// fields (for the debugger) read it, and only through this type, so a leak is a compile error
/// (tests/engine/test_observation_boundary.cpp).
///
/// Built by whoever runs episodes (engine::run_eval, the demo, the debugger) from the building
/// the simulator holds, once per building, and shared read-only by every episode on it.
#include <memory>
#include <vector>

#include "engine/geodesic.h"
#include "sim/building.h"
#include "sim/simulator.h"

namespace toponav::engine {

class GroundTruth {
 public:
  /// @param visible_objects object ids each viewpoint sees (sim/object_visibility.h)
  GroundTruth(std::shared_ptr<const sim::Building> building,
              std::shared_ptr<const std::vector<std::vector<int>>> visible_objects);
  /// @brief The ground truth of the building a simulator runs (shares its tables).
  static std::shared_ptr<const GroundTruth> of(const sim::Simulator& world);

  const sim::Building& building() const { return *building_; }
  const sim::NavGraph& nav() const { return building_->nav; }
  const std::vector<std::vector<int>>& visible_objects() const { return *visible_; }
  /// @brief Region index and type code of viewpoint `vp` (-1 / 0 when unlabelled).
  int region(int vp) const { return nav().viewpoints[static_cast<size_t>(vp)].region_index; }
  char type(int vp) const { return nav().viewpoints[static_cast<size_t>(vp)].region_code; }

 private:
  std::shared_ptr<const sim::Building> building_;
  std::shared_ptr<const std::vector<std::vector<int>>> visible_;
};

/// @brief What an oracle slot is told about the current step: the ground truth, where the agent
/// is (a viewpoint index of the building), the teacher's distance field towards the episode's
/// success viewpoints, and the episode's seed (the noisy oracle's draws).
struct OracleQuery {
  const GroundTruth* truth = nullptr;
  int viewpoint = -1;
  const DistanceField* to_goal = nullptr;
  uint64_t seed = 0;
};

}  // namespace toponav::engine
