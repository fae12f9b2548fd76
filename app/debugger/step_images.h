#pragma once
/// @file
/// @brief The images a step's panels show — its panorama (rendered again: rendering is
/// deterministic, DESIGN.md Conventions: Traces), depth / region overlays, the current floor's
/// map — uploaded as textures and cached, so scrubbing re-renders only what changed.
#include <future>
#include <map>
#include <unordered_map>
#include <memory>
#include <string>

#include "app/debugger/gl_renderer.h"
#include "engine/trace.h"
#include "sim/building.h"
#include "sim/render/panorama_renderer.h"
#include "ui/episode_view.h"
#include "ui/top_down_map.h"

namespace toponav::app {

/// @brief The building a trace names: `<buildings_override or trace root>/<building id>/`.
/// Returns null (with a warning on stderr) when it does not exist, so the panels show placeholders.
/// The last few buildings are cached, so the episodes of one building load it once.
/// `textures` resolves its furniture textures (sim::load_building).
/// @throws sim::Error when it exists but cannot be read
std::shared_ptr<const sim::Building> load_trace_building(const engine::Trace& trace, const std::string& buildings_override,
                                                         std::shared_ptr<sim::TextureStore> textures);

class StepImages {
 public:
  /// @param building may be null (then only placeholders)
  StepImages(GlRenderer& gl, std::shared_ptr<const sim::Building> building, int pano_width, int pano_height);
  ~StepImages();
  StepImages(const StepImages&) = delete;
  StepImages& operator=(const StepImages&) = delete;

  /// @brief Fills the image fields of `view` (its trace, step and hop set) for `overlay`.
  void fill(ui::EpisodeView& view, ui::PanoOverlay overlay);
  /// @brief Starts ray casting the panorama of step `next` (`hop` along its hop, see
  /// EpisodeView::hop) on a worker thread, so that the fill() for it finds it done (a video
  /// renders the next frame's panorama while this frame is drawn).
  void prefetch(const engine::StepRecord& next, double hop = 0.0);

  const sim::Building* building() const { return building_.get(); }

 private:
  /// @brief Where the panorama of `r` is seen from, `hop` along its hop.
  Eigen::Vector3f eye(const engine::StepRecord& r, double hop) const;
  struct FloorMap {
    ui::TopDownMap map;
    ui::Texture texture;
  };
  GlRenderer& gl_;
  std::shared_ptr<const sim::Building> building_;
  std::shared_ptr<const sim::PanoramaRenderer> renderer_;
  int pano_w_, pano_h_;
  sim::RenderOutput pano_;
  std::string pano_key_;          //!< (viewpoint, heading) of the rendered panorama
  sim::RenderOutput next_pano_;   //!< prefetch(): being rendered by next_
  std::string next_key_;
  std::future<void> next_;
  std::string overlay_key_;
  ui::Texture pano_tex_, overlay_tex_;
  ui::FloorLevels levels_;
  std::map<std::vector<int>, FloorMap> maps_;  //!< by the floors drawn (the ones a trace's paths touch)
  std::unordered_map<std::string, int> index_;  //!< viewpoint id → index in the building's graph
};

}  // namespace toponav::app
