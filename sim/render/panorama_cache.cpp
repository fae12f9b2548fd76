#include "sim/render/panorama_cache.h"

#include <cstring>
#include <string>

#include "sim/error.h"

namespace toponav::sim {
namespace {

/// Bits of an angle, −0 folded into +0 (they render identically).
uint64_t bits(double a) {
  if (a == 0.0) a = 0.0;
  uint64_t b;
  std::memcpy(&b, &a, sizeof b);
  return b;
}

ViewKey normalised(ViewKey k) {
  if (k.kind == ViewKind::kPanorama) k.vfov = 0.0;
  return k;
}

std::vector<Eigen::Vector3f> positions(const Building& b) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(b.nav.viewpoints.size());
  for (const Viewpoint& v : b.nav.viewpoints) out.push_back(v.position.cast<float>());
  return out;
}

}  // namespace

bool ViewKey::operator==(const ViewKey& o) const {
  return viewpoint == o.viewpoint && bits(heading) == bits(o.heading) && bits(elevation) == bits(o.elevation) &&
         width == o.width && height == o.height && kind == o.kind && bits(vfov) == bits(o.vfov);
}

size_t PanoramaCache::KeyHash::operator()(const ViewKey& k) const {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint64_t v) { h = (h ^ v) * 1099511628211ull; h ^= h >> 29; };
  mix(static_cast<uint64_t>(static_cast<uint32_t>(k.viewpoint)));
  mix(bits(k.heading));
  mix(bits(k.elevation));
  mix((static_cast<uint64_t>(static_cast<uint32_t>(k.width)) << 32) | static_cast<uint32_t>(k.height));
  mix(static_cast<uint64_t>(k.kind));
  mix(bits(k.vfov));
  return static_cast<size_t>(h);
}

PanoramaCache::PanoramaCache(std::shared_ptr<const PanoramaRenderer> renderer, const Building& building,
                             PanoramaCacheConfig config)
    : renderer_(std::move(renderer)), positions_(positions(building)), config_(config) {
  if (!renderer_) throw Error("panorama cache", "no renderer");
  if (config_.capacity_bytes == 0) throw Error("panorama cache", "capacity_bytes must be > 0");
}

size_t PanoramaCache::bytes_of(const RenderOutput& r) {
  return sizeof(RenderOutput) + r.rgb.size() + r.depth.size() * sizeof(float) +
         (r.region.size() + r.object.size()) * sizeof(int);
}

std::shared_ptr<const RenderOutput> PanoramaCache::panorama(int viewpoint, double heading, int width, int height,
                                                            double elevation) {
  ViewKey k;
  k.viewpoint = viewpoint;
  k.heading = heading;
  k.elevation = elevation;
  k.width = width;
  k.height = height;
  return get(k);
}

std::shared_ptr<const RenderOutput> PanoramaCache::perspective(int viewpoint, double heading, double elevation,
                                                               double vfov, int width, int height) {
  ViewKey k;
  k.viewpoint = viewpoint;
  k.heading = heading;
  k.elevation = elevation;
  k.width = width;
  k.height = height;
  k.kind = ViewKind::kPerspective;
  k.vfov = vfov;
  return get(k);
}

std::shared_ptr<const RenderOutput> PanoramaCache::find(const ViewKey& raw) {
  const ViewKey key = normalised(raw);
  std::lock_guard<std::mutex> lock(mu_);
  auto it = index_.find(key);
  if (it == index_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->second;
}

std::shared_ptr<const RenderOutput> PanoramaCache::get(const ViewKey& raw) {
  const ViewKey key = normalised(raw);
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = index_.find(key); it != index_.end()) {
      ++stats_.hits;
      lru_.splice(lru_.begin(), lru_, it->second);
      return it->second->second;
    }
    ++stats_.misses;
  }
  std::shared_ptr<const RenderOutput> view = render(key);  // outside the lock: renders overlap
  std::lock_guard<std::mutex> lock(mu_);
  if (auto it = index_.find(key); it != index_.end()) {  // another thread was faster
    lru_.splice(lru_.begin(), lru_, it->second);
    return it->second->second;
  }
  insert_locked(key, view);
  return view;
}

std::shared_ptr<const RenderOutput> PanoramaCache::render(const ViewKey& k) const {
  if (k.viewpoint < 0 || k.viewpoint >= static_cast<int>(positions_.size()))
    throw Error("panorama cache", "viewpoint index " + std::to_string(k.viewpoint) + " of " +
                                      std::to_string(positions_.size()));
  const Eigen::Vector3f& p = positions_[k.viewpoint];
  if (k.kind == ViewKind::kPanorama)
    return std::make_shared<const RenderOutput>(renderer_->render_panorama(p, k.heading, k.width, k.height, k.elevation));
  return std::make_shared<const RenderOutput>(
      renderer_->render_perspective(p, k.heading, k.elevation, k.vfov, k.width, k.height));
}

void PanoramaCache::insert_locked(const ViewKey& key, std::shared_ptr<const RenderOutput> view) {
  const size_t size = bytes_of(*view);
  lru_.emplace_front(key, std::move(view));
  index_.emplace(key, lru_.begin());
  stats_.bytes += size;
  ++stats_.entries;
  // Evict from the cold end; the view just added stays even if it alone exceeds the capacity,
  // so a caller always gets its view back.
  while (stats_.entries > 1 && (stats_.bytes > config_.capacity_bytes ||
                                (config_.max_entries > 0 && stats_.entries > config_.max_entries))) {
    const Entry& cold = lru_.back();
    stats_.bytes -= bytes_of(*cold.second);
    index_.erase(cold.first);
    lru_.pop_back();
    --stats_.entries;
    ++stats_.evictions;
  }
}

PanoramaCacheStats PanoramaCache::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

void PanoramaCache::clear() {
  std::lock_guard<std::mutex> lock(mu_);
  lru_.clear();
  index_.clear();
  stats_ = {};
}

}  // namespace toponav::sim
