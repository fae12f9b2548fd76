#include "engine/ground_truth.h"

#include "sim/error.h"

namespace toponav::engine {

GroundTruth::GroundTruth(std::shared_ptr<const sim::Building> building,
                         std::shared_ptr<const std::vector<std::vector<int>>> visible_objects)
    : building_(std::move(building)), visible_(std::move(visible_objects)) {
  if (!building_ || !visible_) throw sim::Error("ground truth", "no building or visibility table");
}

std::shared_ptr<const GroundTruth> GroundTruth::of(const sim::Simulator& world) {
  return std::make_shared<const GroundTruth>(world.building_ptr(), world.visibility_ptr());
}

}  // namespace toponav::engine
