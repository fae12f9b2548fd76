#pragma once
/// @file
/// @brief Labelled panorama sets for the room classifier: every included, labelled viewpoint of
/// a folder of buildings rendered lit at heading 0 (the simulator's renderer settings and
/// 512×256 size), box-filtered to the classifier's input size.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "models/room_classifier_training.h"
#include "sim/render/panorama_renderer.h"

namespace toponav::engine {

/// @brief How a panorama set is made.
struct PanoramaSetConfig {
  std::vector<std::pair<int, int>> sizes{{128, 64}};  //!< input sizes (width, height) to produce
  int render_width = 512, render_height = 256;        //!< px, rendered, then box-filtered to each size
  sim::RenderConfig render;                           //!< lit, as the simulator renders
  std::shared_ptr<sim::TextureStore> textures;        //!< where the buildings' furniture textures resolve
  std::string classes = models::kDefaultRoomClasses;  //!< codes kept; others are counted in `dropped`
};

/// @brief The set a classifier of `c` is trained or scored on: its input size and classes,
/// rendered at its render size (the caller sets textures and render threads).
PanoramaSetConfig panorama_set_config(const models::RoomClassifierConfig& c);

/// @brief Images of every requested size plus where each came from.
struct PanoramaSet {
  std::vector<models::ImageSet> images;   //!< one per PanoramaSetConfig::sizes entry, same order of samples
  std::vector<int> building;              //!< per sample: index into building_ids
  std::vector<std::string> viewpoint;     //!< per sample: image_id
  std::vector<std::string> building_ids;
  std::map<char, int> dropped;            //!< labelled viewpoints whose code is not a class
};

/// @brief Called after each building with (done, total).
using PanoramaSetProgress = std::function<void(int done, int total)>;

/// @brief Renders the set. Buildings without a mesh are skipped with a warning on stderr.
/// @throws sim::Error on unreadable buildings; models::Error on a size that does not divide the render size.
PanoramaSet render_panorama_set(const std::vector<std::filesystem::path>& buildings, const PanoramaSetConfig& config,
                                const PanoramaSetProgress& progress = {});

/// @brief Box-filter sums of one panorama at `width` × `height` appended to `set` with `label`.
void append_panorama(const sim::RenderOutput& pano, int label, models::ImageSet& set);

}  // namespace toponav::engine

namespace toponav::engine {

/// @brief A cache of rendered sets (rendering is deterministic, so a cached set equals a fresh
/// one): `dir/pset-<hash>.bin`, the hash over the building folders' names, the sizes, the
/// render size and the classes. Returns the cached set, or renders, stores and returns it.
/// An unreadable cache file is re-rendered (with a warning), never trusted.
PanoramaSet cached_panorama_set(const std::filesystem::path& cache_dir, const std::vector<std::filesystem::path>& buildings,
                                const PanoramaSetConfig& config, const PanoramaSetProgress& progress = {});

}  // namespace toponav::engine
