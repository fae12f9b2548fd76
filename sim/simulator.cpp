#include "sim/simulator.h"

#include <cmath>

#include "sim/error.h"

namespace toponav::sim {

double heading_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  double h = std::atan2(b.x() - a.x(), b.y() - a.y());
  if (h < 0) h += 2.0 * M_PI;
  return h;
}

namespace {
double wrap(double a) {  // to (-π, π]
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0) a += 2.0 * M_PI;
  return a - M_PI;
}
}  // namespace

Simulator::Simulator(std::shared_ptr<const Building> building, SimulatorConfig config)
    : building_(std::move(building)), config_(config) {
  if (!building_) throw Error("simulator", "no building");
  if (config_.pano_width < 1 || config_.pano_height < 1)
    throw Error("simulator", "panorama size must be positive");
  visible_ = std::make_shared<const std::vector<std::vector<int>>>(
      visible_objects(*building_, config_.object_range));
  if (config_.world_panorama && (config_.world_pano_width < 1 || config_.world_pano_height < 1))
    throw Error("simulator", "world panorama size must be positive");
  if (building_->has_geometry() && (config_.render || config_.world_panorama))
    renderer_ = std::make_shared<const PanoramaRenderer>(*building_, config_.render_config);
  if (renderer_ && config_.cache_bytes > 0) {
    PanoramaCacheConfig cc;
    cc.capacity_bytes = config_.cache_bytes;
    cache_ = std::make_shared<PanoramaCache>(renderer_, *building_, cc);
  }
}

std::shared_ptr<const RenderOutput> Simulator::render(int index, double heading, int width, int height) const {
  if (cache_) return cache_->panorama(index, heading, width, height);
  return std::make_shared<RenderOutput>(
      renderer_->render_panorama(building_->nav.viewpoints[index].position.cast<float>(), heading, width, height));
}

Observation Simulator::observe(int index, double heading, bool done) const {
  const NavGraph& g = building_->nav;
  Observation o;
  o.viewpoint_index = index;
  o.viewpoint = g.viewpoints[index].id;
  o.position = g.viewpoints[index].position;
  o.heading = heading;
  o.done = done;
  for (int j : g.neighbours(index)) {
    Candidate c;
    c.viewpoint = g.viewpoints[j].id;
    c.index = j;
    const Eigen::Vector3d d = g.viewpoints[j].position - o.position;
    c.heading = heading_between(o.position, g.viewpoints[j].position);
    c.rel_heading = wrap(c.heading - heading);
    c.elevation = std::atan2(d.z(), std::hypot(d.x(), d.y()));
    c.distance = d.norm();
    c.position = g.viewpoints[j].position;
    o.candidates.push_back(c);
  }
  o.building_id = building_->id;
  if (renderer_ && config_.render) o.panorama = render(index, heading, config_.pano_width, config_.pano_height);
  if (renderer_ && config_.world_panorama) {
    // Captures the renderer and cache by shared_ptr: the image can be asked for after the simulator is gone.
    o.world_panorama = std::make_shared<const LazyImage>(
        [renderer = renderer_, cache = cache_, at = Eigen::Vector3f(o.position.cast<float>()), index, w = config_.world_pano_width,
         h = config_.world_pano_height]() -> std::shared_ptr<const RenderOutput> {
          const std::shared_ptr<const RenderOutput> full =
              cache ? cache->panorama(index, 0.0, w, h) : std::make_shared<RenderOutput>(renderer->render_panorama(at, 0.0, w, h));
          auto seen = std::make_shared<RenderOutput>();
          seen->width = full->width;
          seen->height = full->height;
          seen->rgb = full->rgb;
          seen->depth = full->depth;
          return seen;
        });
  }
  for (int id : (*visible_)[index]) {
    const Object* obj = nullptr;
    for (const Object& x : building_->objects)
      if (x.id == id) obj = &x;
    const Eigen::Vector3d c = obj->box.center(), d = c - o.position;
    o.objects.push_back({obj->id, obj->cls, heading_between(o.position, c),
                         std::atan2(d.z(), std::hypot(d.x(), d.y())), d.norm()});
  }
  return o;
}

Observation Simulator::reset(const EpisodeStart& start) {
  const auto idx = building_->nav.find(start.viewpoint);
  if (!idx) throw Error(building_->id, "unknown start viewpoint " + start.viewpoint);
  if (!building_->nav.viewpoints[*idx].included)
    throw Error(building_->id, "start viewpoint " + start.viewpoint + " is excluded");
  current_ = observe(*idx, start.heading, false);
  return current_;
}

Observation Simulator::step(const Action& action) {
  if (current_.viewpoint_index < 0) throw Error(building_->id, "step before reset");
  if (current_.done) throw Error(building_->id, "step after STOP");
  if (action.is_stop()) {
    current_.done = true;
    return current_;
  }
  for (const Candidate& c : current_.candidates)
    if (c.viewpoint == action.viewpoint) {
      current_ = observe(c.index, c.heading, false);
      return current_;
    }
  throw Error(building_->id, "viewpoint " + action.viewpoint + " is not a navigable candidate of " +
                                 current_.viewpoint);
}

}  // namespace toponav::sim
