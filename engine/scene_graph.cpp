#include "engine/scene_graph.h"

#include <algorithm>
#include <cmath>

namespace toponav::engine {
namespace {

void add_edge(std::vector<std::pair<int, int>>& edges, int a, int b) {
  if (a == b) return;
  const std::pair<int, int> e{std::min(a, b), std::max(a, b)};
  if (std::find(edges.begin(), edges.end(), e) == edges.end()) edges.push_back(e);
}

}  // namespace

int SceneGraph::camera_at(int vp) const {
  for (const CameraNode& c : cameras)
    if (c.viewpoint == vp) return c.id;
  return -1;
}

int SceneGraph::add_camera(int vp, const std::string& vp_id, const Eigen::Vector3d& pos,
                           ClassDistribution probs, int room, int step) {
  CameraNode c;
  c.id = static_cast<int>(cameras.size());
  c.viewpoint = vp;
  c.viewpoint_id = vp_id;
  c.position = pos;
  c.step = step;
  if (room < 0) {
    RoomNode r;
    r.id = static_cast<int>(rooms.size());
    r.log_probs.assign(probs.size(), 0.0);
    rooms.push_back(r);
    room = r.id;
  }
  RoomNode& r = rooms[room];
  r.cameras.push_back(c.id);
  // Normalised product of member distributions, in log space (a floor keeps zeros finite).
  double top = -1e300;
  for (size_t k = 0; k < probs.size(); ++k) {
    r.log_probs[k] += std::log(std::max(probs[k], 1e-12));
    top = std::max(top, r.log_probs[k]);
  }
  r.probs.assign(probs.size(), 0.0);
  double sum = 0.0;
  for (size_t k = 0; k < probs.size(); ++k) sum += r.probs[k] = std::exp(r.log_probs[k] - top);
  for (double& p : r.probs) p /= sum;
  c.probs = std::move(probs);
  c.room = room;
  cameras.push_back(std::move(c));
  return cameras.back().id;
}

void SceneGraph::connect(int a, int b) {
  add_edge(camera_edges, a, b);
  add_edge(room_edges, cameras[a].room, cameras[b].room);
}

}  // namespace toponav::engine
