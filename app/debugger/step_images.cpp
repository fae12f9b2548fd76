#include "app/debugger/step_images.h"

#include <set>

#include <cstdio>
#include <filesystem>

#include "ui/image_output.h"
#include "sim/building_io.h"
#include "sim/error.h"

namespace toponav::app {
namespace fs = std::filesystem;

std::shared_ptr<const sim::Building> load_trace_building(const engine::Trace& trace, const std::string& buildings_override,
                                                         std::shared_ptr<sim::TextureStore> textures) {
  const fs::path root = buildings_override.empty() ? fs::path(trace.buildings_root) : fs::path(buildings_override);
  const fs::path dir = root / trace.building;
  if (!fs::exists(dir / "connectivity.json")) {
    // given explicitly, a folder without the trace's building is a mistake: one line, no video of placeholders
    if (!buildings_override.empty())
      throw sim::Error(dir.string(), "not a building directory: --buildings " + buildings_override + " lacks building " +
                                         trace.building + " of trace " + trace.instr_id);
    std::fprintf(stderr, "toponav: warning: building %s not found; drawing placeholders (pass --buildings DIR)\n",
                 dir.string().c_str());
    return nullptr;
  }
  // loading a mesh and building its BVH cost far more than a frame: keep the last buildings
  static std::vector<std::pair<std::string, std::shared_ptr<const sim::Building>>> cache;
  const std::string key = fs::absolute(dir).lexically_normal().string();
  // a trace edited or mixed up to name another building would show that building's panoramas
  // under its own labels: its every viewpoint must be the building's
  const auto checked = [&](std::shared_ptr<const sim::Building> b) {
    engine::check_trace_of(trace, *b, "trace " + trace.instr_id + " (building " + dir.string() + ")");
    return b;
  };
  for (const auto& [k, b] : cache)
    if (k == key) return checked(b);
  auto b = checked(std::make_shared<const sim::Building>(sim::load_building(dir, true, std::move(textures))));
  if (cache.size() >= 4) cache.erase(cache.begin());
  cache.emplace_back(key, b);
  return b;
}

namespace {

/// One renderer per building in memory (Embree scene build and commit once).
std::shared_ptr<const sim::PanoramaRenderer> renderer_for(const std::shared_ptr<const sim::Building>& b) {
  static std::vector<std::pair<std::weak_ptr<const sim::Building>, std::shared_ptr<const sim::PanoramaRenderer>>> cache;
  std::erase_if(cache, [](const auto& e) { return e.first.expired(); });
  for (const auto& [w, r] : cache)
    if (w.lock() == b) return r;
  // two render threads: llvmpipe rasterises the ImGui frame on the same two cores meanwhile
  sim::RenderConfig rc;
  rc.threads = 2;
  auto r = std::make_shared<const sim::PanoramaRenderer>(*b, rc);
  cache.emplace_back(b, r);
  return r;
}

}  // namespace

StepImages::StepImages(GlRenderer& gl, std::shared_ptr<const sim::Building> building, int pano_width, int pano_height)
    : gl_(gl), building_(std::move(building)), pano_w_(pano_width), pano_h_(pano_height) {
  if (building_ && building_->has_geometry()) renderer_ = renderer_for(building_);
  if (building_) {
    levels_ = ui::floor_levels(*building_);
    for (size_t i = 0; i < building_->nav.viewpoints.size(); ++i) index_[building_->nav.viewpoints[i].id] = static_cast<int>(i);
  }
}

StepImages::~StepImages() {
  if (next_.valid()) next_.wait();
  gl_.release(pano_tex_);
  gl_.release(overlay_tex_);
  for (auto& [f, m] : maps_) gl_.release(m.texture);
}

namespace {

std::string pano_key(const engine::StepRecord& r, double hop) {
  char key[160];
  std::snprintf(key, sizeof key, "%s@%.6f+%.4f", r.viewpoint.c_str(), r.heading, hop);
  return key;
}

}  // namespace

Eigen::Vector3f StepImages::eye(const engine::StepRecord& r, double hop) const {
  Eigen::Vector3d p = r.position;
  if (hop > 0.0 && r.chosen >= 0) {
    const int to = r.candidates[static_cast<size_t>(r.chosen)].index;
    if (to >= 0 && to < building_->nav.size()) p += hop * (building_->nav.viewpoints[static_cast<size_t>(to)].position - p);
  }
  return p.cast<float>();
}

void StepImages::prefetch(const engine::StepRecord& next, double hop) {
  if (!renderer_) return;
  const std::string key = pano_key(next, hop);
  if (key == pano_key_ || (next_.valid() && key == next_key_)) return;
  if (next_.valid()) next_.get();
  next_key_ = key;
  const Eigen::Vector3f position = eye(next, hop);
  const double heading = next.heading;
  next_ = std::async(std::launch::async, [this, position, heading] {
    renderer_->render_panorama_into(next_pano_, position, heading, pano_w_, pano_h_);
  });
}

void StepImages::fill(ui::EpisodeView& view, ui::PanoOverlay overlay) {
  const engine::StepRecord& r = view.record();
  view.building = building_.get();
  if (renderer_) {
    const std::string key = pano_key(r, view.hop);
    if (pano_key_ != key) {
      if (next_.valid()) {
        next_.get();  // rethrows a render error
        if (next_key_ == key) std::swap(pano_, next_pano_);
      }
      if (next_key_ != key) renderer_->render_panorama_into(pano_, eye(r, view.hop), r.heading, pano_w_, pano_h_);
      next_key_.clear();
      gl_.upload_rgb(pano_.rgb.data(), pano_.width, pano_.height, pano_tex_);
      pano_key_ = key;
      overlay_key_.clear();
    }
    view.panorama = pano_tex_;
    if (overlay != ui::PanoOverlay::kNone) {
      const std::string okey = pano_key_ + (overlay == ui::PanoOverlay::kDepth ? "d" : "r");
      if (overlay_key_ != okey) {
        gl_.upload(overlay == ui::PanoOverlay::kDepth ? ui::depth_image(pano_) : ui::id_image(pano_.region, pano_.width, pano_.height),
                   overlay_tex_);
        overlay_key_ = okey;
      }
      view.overlay = overlay_tex_;
    }
  }
  if (building_ && r.viewpoint_index >= 0 && r.viewpoint_index < static_cast<int>(levels_.viewpoint_level.size())) {
    // every floor the agent's path or the episode's shortest path touches, side by side
    std::set<int> levels;
    auto add = [&](int vp) {
      if (vp >= 0 && static_cast<size_t>(vp) < levels_.viewpoint_level.size()) levels.insert(levels_.viewpoint_level[static_cast<size_t>(vp)]);
    };
    for (const engine::StepRecord& s : view.trace->steps) add(s.viewpoint_index);
    for (const std::string& id : view.trace->episode.path)
      if (auto it = index_.find(id); it != index_.end()) add(it->second);
    std::vector<int> floors;
    for (int l : levels) floors.push_back(levels_.ids[static_cast<size_t>(l)]);
    auto it = maps_.find(floors);
    if (it == maps_.end()) {
      ui::TopDownMapConfig mc;
      mc.floors = floors;
      mc.legend = false;
      mc.max_panel_px = floors.size() > 1 ? 420 : 600;
      FloorMap fm;
      fm.map = ui::draw_top_down_map(*building_, mc);
      gl_.upload(fm.map.image, fm.texture);
      it = maps_.emplace(floors, std::move(fm)).first;
    }
    view.map = &it->second.map;
    view.map_texture = it->second.texture;
  }
}

}  // namespace toponav::app
