#include "engine/mapping_check.h"

#include <algorithm>
#include <map>

namespace toponav::engine {

namespace {

/// A camera's true region: the truth of a step that stood at its viewpoint (the step that added
/// it, in a real trace), or -1 when no step did.
int region_of(const std::vector<StepRecord>& steps, const CameraNode& c) {
  if (c.step >= 0 && static_cast<size_t>(c.step) < steps.size() && steps[static_cast<size_t>(c.step)].viewpoint == c.viewpoint_id)
    return steps[static_cast<size_t>(c.step)].truth.region;
  for (const StepRecord& s : steps)
    if (s.viewpoint == c.viewpoint_id) return s.truth.region;
  return -1;
}

}  // namespace

int MappingCheck::merges() const { return static_cast<int>(std::count(room_merged.begin(), room_merged.end(), true)); }
int MappingCheck::splits() const { return static_cast<int>(std::count(room_split.begin(), room_split.end(), true)); }

MappingCheck check_mapping(const std::vector<StepRecord>& steps, size_t step) {
  MappingCheck m;
  if (step >= steps.size()) return m;
  const SceneGraph& g = steps[step].graph;
  m.camera_region.assign(g.cameras.size(), -1);
  for (size_t c = 0; c < g.cameras.size(); ++c) m.camera_region[c] = region_of(steps, g.cameras[c]);
  m.room_region.assign(g.rooms.size(), -1);
  m.room_merged.assign(g.rooms.size(), false);
  for (size_t r = 0; r < g.rooms.size(); ++r) {
    std::vector<std::pair<int, int>> counts;  // (region, cameras), in order of first appearance
    for (int c : g.rooms[r].cameras) {
      if (c < 0 || static_cast<size_t>(c) >= g.cameras.size() || m.camera_region[static_cast<size_t>(c)] < 0) continue;
      const int region = m.camera_region[static_cast<size_t>(c)];
      auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& p) { return p.first == region; });
      if (it == counts.end()) counts.push_back({region, 1});
      else ++it->second;
    }
    if (counts.empty()) continue;
    m.room_region[r] = std::max_element(counts.begin(), counts.end(), [](const auto& a, const auto& b) {
                         return a.second < b.second;  // first of equals wins
                       })->first;
    m.room_merged[r] = counts.size() > 1;
  }
  m.camera_misjoined.assign(g.cameras.size(), false);
  for (size_t c = 0; c < g.cameras.size(); ++c) {
    const int room = g.cameras[c].room;
    if (room >= 0 && static_cast<size_t>(room) < g.rooms.size() && m.camera_region[c] >= 0)
      m.camera_misjoined[c] = m.camera_region[c] != m.room_region[static_cast<size_t>(room)];
  }
  std::map<int, int> rooms_of_region;
  for (int region : m.room_region)
    if (region >= 0) ++rooms_of_region[region];
  m.room_split.assign(g.rooms.size(), false);
  for (size_t r = 0; r < g.rooms.size(); ++r) m.room_split[r] = m.room_region[r] >= 0 && rooms_of_region[m.room_region[r]] > 1;
  return m;
}

bool wrong_merge_at(const std::vector<StepRecord>& steps, size_t step) {
  if (step >= steps.size() || !steps[step].new_camera || steps[step].truth.region < 0) return false;  // no truth: no verdict
  const StepRecord& r = steps[step];
  const SceneGraph& g = r.graph;
  if (r.room < 0 || static_cast<size_t>(r.room) >= g.rooms.size() || g.rooms[static_cast<size_t>(r.room)].cameras.size() < 2)
    return false;  // a new room: no join
  bool known = false;
  for (int c : g.rooms[static_cast<size_t>(r.room)].cameras)
    if (c != r.camera && c >= 0 && static_cast<size_t>(c) < g.cameras.size()) {
      const int region = region_of(steps, g.cameras[static_cast<size_t>(c)]);
      if (region == r.truth.region) return false;  // joined a room holding a camera of its own region
      known = known || region >= 0;
    }
  return known;
}

bool split_at(const std::vector<StepRecord>& steps, size_t step) {
  if (step >= steps.size() || !steps[step].new_camera || steps[step].truth.region < 0) return false;  // no truth: no verdict
  const StepRecord& r = steps[step];
  const SceneGraph& g = r.graph;
  if (r.room < 0 || static_cast<size_t>(r.room) >= g.rooms.size() || g.rooms[static_cast<size_t>(r.room)].cameras.size() != 1)
    return false;  // joined an existing room: not a new node
  for (const CameraNode& c : g.cameras)
    if (c.id != r.camera && region_of(steps, c) == r.truth.region) return true;
  return false;
}

}  // namespace toponav::engine
