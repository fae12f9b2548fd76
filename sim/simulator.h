#pragma once
/// @file
/// @brief The simulator: reset(episode) → Observation, step(action) → Observation (DESIGN.md).
/// Works on buildings with geometry (panoramas, visible objects) and graph-only ones (neither).
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sim/building.h"
#include "sim/object_visibility.h"
#include "sim/render/panorama_cache.h"
#include "sim/render/panorama_renderer.h"

namespace toponav::sim {

/// @brief A navigable hop from the current viewpoint (MatterSim's navigableLocations).
struct Candidate {
  std::string viewpoint;    //!< image_id
  int index = -1;           //!< index in the building's NavGraph
  double heading = 0.0;     //!< absolute heading towards it, radians (MatterSim convention)
  double rel_heading = 0.0; //!< relative to the agent's heading, radians in (-π, π]
  double elevation = 0.0;   //!< radians, up positive
  double distance = 0.0;    //!< m, 3D
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  //!< its camera centre, m (MatterSim's x, y, z)
};

/// @brief An object seen from the current viewpoint (a grounding candidate for object goals).
struct VisibleObject {
  int id = -1;
  std::string cls;
  double heading = 0.0;     //!< absolute heading to its box centre, radians
  double elevation = 0.0;   //!< radians
  double distance = 0.0;    //!< m to its box centre
};

/// @brief A sensor image rendered on first use and kept (thread-safe; copies of an observation
/// share it), so an observation costs no render unless its pixels are looked at — a perception
/// that remembers a viewpoint never asks twice.
class LazyImage {
 public:
  explicit LazyImage(std::function<std::shared_ptr<const RenderOutput>()> render) : render_(std::move(render)) {}
  /// @brief The image (rendered by the first call).
  const RenderOutput& get() const {
    std::call_once(once_, [this] { image_ = render_(); });
    return *image_;
  }

 private:
  std::function<std::shared_ptr<const RenderOutput>()> render_;
  mutable std::once_flag once_;
  mutable std::shared_ptr<const RenderOutput> image_;
};

/// @brief What the agent perceives after reset or a step.
struct Observation {
  std::string viewpoint;                 //!< image_id
  int viewpoint_index = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  //!< camera centre, m
  double heading = 0.0;                  //!< radians
  double elevation = 0.0;                //!< radians
  std::string building_id;               //!< the scan (MatterSim's scanId)
  std::shared_ptr<const RenderOutput> panorama;  //!< null for graph-only buildings or when off
  /// World-aligned panorama (centre column along heading 0, as MP3D's skyboxes): what a learned
  /// perception sees, so it does not depend on the agent's heading. Colour and depth only: the
  /// region and object label channels are left empty (they are ground truth). Rendered when first
  /// looked at. Null unless SimulatorConfig::world_panorama (and for graph-only buildings).
  std::shared_ptr<const LazyImage> world_panorama;
  std::vector<Candidate> candidates;     //!< sorted by viewpoint index
  std::vector<VisibleObject> objects;    //!< empty for graph-only buildings
  bool done = false;                     //!< STOP was taken
};

/// @brief Where an episode starts.
struct EpisodeStart {
  std::string viewpoint;  //!< start image_id
  double heading = 0.0;   //!< radians
};

/// @brief An action: move to a candidate viewpoint (by id) or STOP.
struct Action {
  std::string viewpoint;  //!< empty = STOP
  static Action stop() { return {}; }
  static Action move_to(std::string id) { return {std::move(id)}; }
  bool is_stop() const { return viewpoint.empty(); }
};

/// @brief Simulator settings, checked once in the constructor.
struct SimulatorConfig {
  bool render = true;         //!< render a panorama per observation (ignored without a mesh)
  int pano_width = 512;       //!< px
  int pano_height = 256;      //!< px
  double object_range = kObjectRange;  //!< m: farthest visible object
  RenderConfig render_config;
  bool world_panorama = false;     //!< also render Observation::world_panorama (needs a mesh)
  int world_pano_width = 512;      //!< px
  int world_pano_height = 256;     //!< px
  /// Bytes of the LRU panorama cache shared by a simulator and its copies (revisits, branches and
  /// replays reuse views); 0 = render every observation afresh.
  size_t cache_bytes = size_t{64} << 20;
};

/// @brief Copyable: copies share the building, renderer and visibility tables (immutable) and
/// carry their own episode state, so an agent holding one can be branched.
class Simulator {
 public:
  /// @throws Error on a bad config.
  Simulator(std::shared_ptr<const Building> building, SimulatorConfig config = {});

  /// @throws Error when the start viewpoint is unknown or excluded.
  Observation reset(const EpisodeStart& start);
  /// @throws Error when the action names a viewpoint that is not a navigable candidate.
  /// Moving turns the agent to face the hop's heading, as MatterSim's makeAction does.
  Observation step(const Action& action);

  const Building& building() const { return *building_; }
  std::shared_ptr<const Building> building_ptr() const { return building_; }
  /// @brief Object ids each viewpoint sees (sim/object_visibility.h).
  const std::vector<std::vector<int>>& visibility() const { return *visible_; }
  std::shared_ptr<const std::vector<std::vector<int>>> visibility_ptr() const { return visible_; }
  const SimulatorConfig& config() const { return config_; }
  const Observation& current() const { return current_; }
  /// @brief The panorama cache's counters (all zero without a cache).
  PanoramaCacheStats cache_stats() const { return cache_ ? cache_->stats() : PanoramaCacheStats{}; }

 private:
  Observation observe(int index, double heading, bool done) const;
  std::shared_ptr<const RenderOutput> render(int index, double heading, int width, int height) const;

  std::shared_ptr<const Building> building_;
  SimulatorConfig config_;
  std::shared_ptr<const PanoramaRenderer> renderer_;
  std::shared_ptr<PanoramaCache> cache_;  //!< shared by copies (thread-safe); null without one
  std::shared_ptr<const std::vector<std::vector<int>>> visible_;  //!< object ids per viewpoint
  Observation current_;
};

/// @brief MatterSim heading from a to b (0 along +y, clockwise from above), radians in [0, 2π).
double heading_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace toponav::sim
