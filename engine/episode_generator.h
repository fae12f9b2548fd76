#pragma once
/// @file
/// @brief Episodes on a building set: room goals (Area-Goal) and object goals (REVERIE-like).
///
/// Episode k is a pure function of (seed, k, the building set): `--count 10` gives the first ten
/// episodes of `--count 1000`. Paths are engine/geodesic.h shortest paths to the nearest goal
/// viewpoint; the start is never in a room of the goal type.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/episode.h"
#include "engine/geodesic.h"
#include "engine/metrics.h"
#include "sim/building.h"

namespace toponav::engine {

/// @brief Included viewpoints within `radius` (Euclidean, between viewpoint positions) of a
/// viewpoint in `seeing`: the success locations of an object goal, as engine/metrics.h scores them.
std::vector<int> object_success_viewpoints(const sim::NavGraph& g, const std::vector<int>& seeing,
                                           double radius = kObjectSuccessRadius);

/// @brief What episode generation needs of one building, computed once (no mesh kept).
struct EpisodeSite {
  /// @brief One way an episode can end: a room type, or an object with its success locations.
  struct Goal {
    char code = 0;             //!< goal room type
    int object_id = -1;        //!< -1 for room goals
    std::string object_class;  //!< "" for room goals
    DistanceField field;       //!< from the goal viewpoints (room goals) / success locations
  };
  std::string id;            //!< building id
  sim::NavGraph nav;
  std::vector<int> starts;   //!< included viewpoints with a room label (not junk), ascending
  std::vector<Goal> goals;   //!< room types in sim::kRegionCodes order, or objects by id
};

/// @brief Prepares a building for `task`. Object goals need geometry: which viewpoints see an
/// object is ray cast on the mesh (sim/object_visibility.h).
/// @throws sim::Error for an object task on a building without geometry
EpisodeSite make_episode_site(const sim::Building& b, Task task);

/// @brief Reports progress, one short line at a time (may be empty).
using EpisodeProgressFn = std::function<void(const std::string&)>;

/// @brief Episode k of a run: building, start, goal, heading and 1–3 instructions drawn from
/// sim::Rng seeded by hash64(task, seed, k). Sites must be in sorted id order.
/// @throws sim::Error when no site offers any episode
Episode generate_episode(const std::vector<EpisodeSite>& sites, Task task, uint64_t seed, int k);

/// @brief Episodes 0..count-1 of a run (path_id = k).
std::vector<Episode> generate_episodes(const std::vector<EpisodeSite>& sites, Task task, uint64_t seed,
                                       int count, const EpisodeProgressFn& progress = {});

/// @brief Loads the sites of every building folder under `dir` (sorted by name; hidden entries
/// skipped), each building read with sim::load_building(dir, mesh only for object tasks).
/// @throws sim::Error for a missing folder, a folder without buildings, a bad building, or a
/// graph-only building in an object task
std::vector<EpisodeSite> load_episode_sites(const std::filesystem::path& dir, Task task,
                                            const EpisodeProgressFn& progress = {});

}  // namespace toponav::engine
