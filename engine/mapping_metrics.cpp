#include "engine/mapping_metrics.h"

#include <map>
#include <set>

namespace toponav::engine {

void MappingTally::add(const SceneGraph& g, const sim::NavGraph& nav) {
  ++episodes_;
  rooms_ += static_cast<long>(g.rooms.size());
  std::set<int> regions;
  std::map<int, std::map<int, int>> by_room, by_region;  // room → region → cameras, and back
  for (const CameraNode& c : g.cameras) {
    const sim::Viewpoint& v = nav.viewpoints[static_cast<size_t>(c.viewpoint)];
    regions.insert(v.region_index);
    by_room[c.room][v.region_index]++;
    by_region[v.region_index][c.room]++;
    ++cameras_;
    camera_ok_ += argmax_code(c.probs) == v.region_code;
    fused_ok_ += argmax_code(g.rooms[static_cast<size_t>(c.room)].probs) == v.region_code;
  }
  visited_ += static_cast<long>(regions.size());
  auto majority = [](const std::map<int, int>& m) {
    std::pair<int, int> best{-1, 0};
    for (const auto& [k, n] : m)
      if (n > best.second) best = {k, n};
    return best;
  };
  for (const auto& [room, m] : by_room) {
    const auto [region, n] = majority(m);
    pure_ += n;
    char type = 0;
    for (const CameraNode& c : g.cameras)
      if (nav.viewpoints[static_cast<size_t>(c.viewpoint)].region_index == region)
        type = nav.viewpoints[static_cast<size_t>(c.viewpoint)].region_code;
    room_type_ok_ += argmax_code(g.rooms[static_cast<size_t>(room)].probs) == type;
  }
  for (const auto& [region, m] : by_region) complete_ += majority(m).second;
}

MappingMetrics MappingTally::result() const {
  MappingMetrics r;
  r.episodes = episodes_;
  if (!episodes_) return r;
  const double e = episodes_, c = cameras_ ? static_cast<double>(cameras_) : 1.0;
  r.rooms_created = rooms_ / e;
  r.rooms_visited = visited_ / e;
  r.purity = 100.0 * pure_ / c;
  r.completeness = 100.0 * complete_ / c;
  r.room_type_accuracy = rooms_ ? 100.0 * room_type_ok_ / static_cast<double>(rooms_) : 0.0;
  r.fused_camera_accuracy = 100.0 * fused_ok_ / c;
  r.camera_accuracy = 100.0 * camera_ok_ / c;
  return r;
}

}  // namespace toponav::engine
