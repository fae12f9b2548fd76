#pragma once
/// @file
/// @brief An LRU cache of rendered views of one building, shared by the simulator and the UI.
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "sim/render/panorama_renderer.h"

namespace toponav::sim {

/// @brief What was rendered: an equirectangular panorama or a pinhole crop.
enum class ViewKind : uint8_t { kPanorama, kPerspective };

/// @brief Identifies one rendered view. Angles are compared bit for bit (after turning −0 into
/// +0): a cached view must be the very bytes a fresh render would give, or replays and agents
/// would depend on what happened to be cached.
struct ViewKey {
  int viewpoint = -1;        //!< index into the building's NavGraph
  double heading = 0.0;      //!< radians
  double elevation = 0.0;    //!< radians
  int width = 0, height = 0; //!< px
  ViewKind kind = ViewKind::kPanorama;
  double vfov = 0.0;         //!< radians; perspective only (0 for panoramas)

  bool operator==(const ViewKey& o) const;
};

/// @brief Settings of a PanoramaCache.
struct PanoramaCacheConfig {
  size_t capacity_bytes = size_t{256} << 20;  //!< evict least recently used views beyond this
  size_t max_entries = 0;                     //!< 0 = no limit on the count
};

/// @brief Counters since construction (or clear()).
struct PanoramaCacheStats {
  size_t hits = 0, misses = 0, evictions = 0;
  size_t entries = 0;  //!< views held now
  size_t bytes = 0;    //!< their buffers, approximately
};

/// @brief Thread-safe LRU cache of views of one building, rendering on a miss.
///
/// Rendering happens outside the lock, so threads asking for different views render in
/// parallel; two threads missing the same view both render it (the same bytes) and the first
/// to finish is kept. Entries are shared_ptr: an evicted view stays valid for its holders.
class PanoramaCache {
 public:
  /// @param renderer the building's renderer
  /// @param building its viewpoints give the camera positions (copied)
  /// @throws Error if renderer is null or capacity_bytes is 0
  PanoramaCache(std::shared_ptr<const PanoramaRenderer> renderer, const Building& building,
                PanoramaCacheConfig config = {});

  /// @brief The panorama of viewpoint `viewpoint` (see PanoramaRenderer::render_panorama).
  /// @throws Error on an unknown viewpoint index or a bad size
  std::shared_ptr<const RenderOutput> panorama(int viewpoint, double heading, int width, int height,
                                               double elevation = 0.0);
  /// @brief A pinhole crop (see PanoramaRenderer::render_perspective).
  std::shared_ptr<const RenderOutput> perspective(int viewpoint, double heading, double elevation,
                                                  double vfov, int width, int height);
  /// @brief The view of `key`, rendered on a miss.
  std::shared_ptr<const RenderOutput> get(const ViewKey& key);
  /// @brief The view of `key` if cached (it becomes most recently used), else nullptr.
  std::shared_ptr<const RenderOutput> find(const ViewKey& key);

  PanoramaCacheStats stats() const;
  void clear();
  const PanoramaRenderer& renderer() const { return *renderer_; }

  /// @brief Bytes a view's buffers take (what capacity_bytes counts).
  static size_t bytes_of(const RenderOutput& r);

 private:
  struct KeyHash {
    size_t operator()(const ViewKey& k) const;
  };
  using Entry = std::pair<ViewKey, std::shared_ptr<const RenderOutput>>;

  std::shared_ptr<const RenderOutput> render(const ViewKey& key) const;
  void insert_locked(const ViewKey& key, std::shared_ptr<const RenderOutput> view);

  const std::shared_ptr<const PanoramaRenderer> renderer_;
  const std::vector<Eigen::Vector3f> positions_;  //!< camera centre per viewpoint index
  const PanoramaCacheConfig config_;
  mutable std::mutex mu_;
  std::list<Entry> lru_;  //!< most recently used first
  std::unordered_map<ViewKey, std::list<Entry>::iterator, KeyHash> index_;
  PanoramaCacheStats stats_;
};

}  // namespace toponav::sim
