#include "engine/room_classifier_data.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <streambuf>
#include <vector>
#include <zlib.h>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "engine/room_classifier_input.h"
#include "models/error.h"
#include "sim/building_io.h"
#include "sim/error.h"

namespace toponav::engine {
namespace fs = std::filesystem;

void append_panorama(const sim::RenderOutput& pano, int label, models::ImageSet& set) {
  const std::vector<int> sums = box_sums(pano, set.width, set.height);  // checks the sizes
  const int box = (pano.width / set.width) * (pano.height / set.height);
  if (set.size() == 0) set.box = box;
  if (set.box != box) throw models::Error("room classifier input", "panoramas of different sizes in one set");
  for (int v : sums) set.sums.push_back(static_cast<uint16_t>(v));  // <= 255 · box: fits for box <= 257
  set.labels.push_back(label);
}

PanoramaSetConfig panorama_set_config(const models::RoomClassifierConfig& c) {
  PanoramaSetConfig pc;
  pc.sizes = {{c.width, c.height}};
  pc.classes = c.classes;
  pc.render_width = c.render_width;
  pc.render_height = c.render_height;
  return pc;
}

PanoramaSet render_panorama_set(const std::vector<fs::path>& buildings, const PanoramaSetConfig& config,
                                const PanoramaSetProgress& progress) {
  PanoramaSet set;
  for (const auto& [w, h] : config.sizes) {
    set.images.emplace_back();
    set.images.back().width = w;
    set.images.back().height = h;
    if (w < 1 || h < 1 || config.render_width % w || config.render_height % h)
      throw models::Error("room classifier input", std::to_string(w) + "x" + std::to_string(h) + " does not divide the render size " +
                                                       std::to_string(config.render_width) + "x" +
                                                       std::to_string(config.render_height));
  }
  int done = 0;
  sim::RenderOutput r;
  for (const fs::path& dir : buildings) {
    const sim::Building b = sim::load_building(dir, true, config.textures);
    if (!b.has_geometry()) {
      std::fprintf(stderr, "toponav: warning: %s has no mesh; skipped\n", dir.c_str());
      continue;
    }
    const int bi = static_cast<int>(set.building_ids.size());
    set.building_ids.push_back(b.id);
    const sim::PanoramaRenderer renderer(b, config.render);
    for (const sim::Viewpoint& v : b.nav.viewpoints) {
      if (!v.included || v.region_code == 0) continue;
      const auto k = config.classes.find(v.region_code);
      if (k == std::string::npos) {
        ++set.dropped[v.region_code];
        continue;
      }
      renderer.render_panorama_into(r, v.position.cast<float>(), 0.0, config.render_width, config.render_height);
      for (models::ImageSet& s : set.images) append_panorama(r, static_cast<int>(k), s);
      set.building.push_back(bi);
      set.viewpoint.push_back(v.id);
    }
    if (progress) progress(++done, static_cast<int>(buildings.size()));
  }
  return set;
}

}  // namespace toponav::engine

namespace toponav::engine {
namespace {

using toponav::fnv1a;

template <class T>
void put(std::ostream& f, const T& v) {
  f.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
bool get(std::ifstream& f, T& v) {
  return static_cast<bool>(f.read(reinterpret_cast<char*>(&v), sizeof v));
}
void put_string(std::ostream& f, const std::string& s) {
  put(f, static_cast<uint32_t>(s.size()));
  f.write(s.data(), static_cast<std::streamsize>(s.size()));
}
bool get_string(std::ifstream& f, std::string& s) {
  uint32_t n = 0;
  if (!get(f, n) || n > (1u << 20)) return false;
  s.resize(n);
  return static_cast<bool>(f.read(s.data(), n));
}

constexpr uint32_t kCacheMagic = 0x54455350;  // "PSET"

/// Passes writes on to `out` and keeps the CRC-32 (zlib) of every byte written.
class CrcWriter final : public std::streambuf {
 public:
  explicit CrcWriter(std::streambuf* out) : out_(out) {}
  uint32_t crc() const { return static_cast<uint32_t>(crc_); }

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    crc_ = crc32_z(crc_, reinterpret_cast<const Bytef*>(s), static_cast<z_size_t>(n));  // 64-bit lengths: a set may pass 4 GiB
    return out_->sputn(s, n);
  }
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
  }

 private:
  std::streambuf* out_;
  uLong crc_ = crc32(0L, Z_NULL, 0);
};

/// The file ends with the CRC-32 of every byte before it: true when it matches (a flipped byte
/// anywhere in the set is caught, not only a truncation). A pass of its own, in 1 MiB blocks, before
/// the parse: no size the file declares is trusted (and allocated) until the whole file checks out.
bool crc_matches(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (!f || ec || size < 4) return false;
  uLong crc = crc32(0L, Z_NULL, 0);
  std::vector<char> block(1 << 20);
  for (uintmax_t left = size - 4; left > 0;) {
    const auto n = static_cast<std::streamsize>(std::min<uintmax_t>(left, block.size()));
    if (!f.read(block.data(), n)) return false;
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(block.data()), static_cast<z_size_t>(n));
    left -= static_cast<uintmax_t>(n);
  }
  uint32_t stored = 0;
  return get(f, stored) && stored == static_cast<uint32_t>(crc);
}

bool read_cache(const fs::path& file, const std::string& key, PanoramaSet& set) {
  if (!crc_matches(file)) return false;
  std::ifstream f(file, std::ios::binary);
  uint32_t magic = 0, n_sets = 0, n = 0, n_b = 0, n_drop = 0;
  std::string k;
  if (!f || !get(f, magic) || magic != kCacheMagic || !get_string(f, k) || k != key) return false;
  if (!get(f, n_b) || n_b > 100000) return false;
  set.building_ids.resize(n_b);
  for (auto& s : set.building_ids)
    if (!get_string(f, s)) return false;
  if (!get(f, n) || n > 10000000) return false;
  set.building.resize(n);
  set.viewpoint.resize(n);
  for (uint32_t i = 0; i < n; ++i)
    if (!get(f, set.building[i]) || !get_string(f, set.viewpoint[i])) return false;
  if (!get(f, n_drop) || n_drop > 256) return false;
  for (uint32_t i = 0; i < n_drop; ++i) {
    char c = 0;
    int v = 0;
    if (!get(f, c) || !get(f, v)) return false;
    set.dropped[c] = v;
  }
  if (!get(f, n_sets) || n_sets > 16) return false;
  set.images.resize(n_sets);
  for (auto& s : set.images) {
    if (!get(f, s.width) || !get(f, s.height) || !get(f, s.box)) return false;
    s.labels.resize(n);
    s.sums.resize(static_cast<size_t>(n) * s.image_values());
    if (!f.read(reinterpret_cast<char*>(s.labels.data()), static_cast<std::streamsize>(n * sizeof(int)))) return false;
    if (!f.read(reinterpret_cast<char*>(s.sums.data()), static_cast<std::streamsize>(s.sums.size() * sizeof(uint16_t))))
      return false;
  }
  uint32_t end = 0;
  return get(f, end) && end == kCacheMagic;
}

void write_cache(const fs::path& file, const std::string& key, const PanoramaSet& set) {
  const auto write = [&](std::ostream& file_stream) {
    CrcWriter crc(file_stream.rdbuf());
    std::ostream f(&crc);
    put(f, kCacheMagic);
    put_string(f, key);
    put(f, static_cast<uint32_t>(set.building_ids.size()));
    for (const auto& s : set.building_ids) put_string(f, s);
    put(f, static_cast<uint32_t>(set.building.size()));
    for (size_t i = 0; i < set.building.size(); ++i) put(f, set.building[i]), put_string(f, set.viewpoint[i]);
    put(f, static_cast<uint32_t>(set.dropped.size()));
    for (const auto& [c, v] : set.dropped) put(f, c), put(f, v);
    put(f, static_cast<uint32_t>(set.images.size()));
    for (const auto& s : set.images) {
      put(f, s.width), put(f, s.height), put(f, s.box);
      f.write(reinterpret_cast<const char*>(s.labels.data()), static_cast<std::streamsize>(s.labels.size() * sizeof(int)));
      f.write(reinterpret_cast<const char*>(s.sums.data()), static_cast<std::streamsize>(s.sums.size() * sizeof(uint16_t)));
    }
    put(f, kCacheMagic);
    f.flush();
    if (!f) file_stream.setstate(std::ios::badbit);  // a failed write through the CRC is the file's failure
    put(file_stream, crc.crc());
  };
  try {
    toponav::write_stream_atomically(file, write);
  } catch (const std::exception& e) {  // a cache that cannot be written costs a re-render, not the run
    std::fprintf(stderr, "toponav: warning: cannot write cache: %s\n", e.what());
  }
}

}  // namespace

PanoramaSet cached_panorama_set(const fs::path& cache_dir, const std::vector<fs::path>& buildings,
                                const PanoramaSetConfig& config, const PanoramaSetProgress& progress) {
  if (cache_dir.empty()) return render_panorama_set(buildings, config, progress);
  {  // before any rendering: a cache that can never be written is an error now, not after the work
    std::error_code ec;
    if (fs::exists(cache_dir, ec) && !fs::is_directory(cache_dir, ec))
      throw sim::Error(cache_dir.string(), "--cache: is a file, not a folder for cached panorama sets");
    for (fs::path p = cache_dir.parent_path(); !p.empty() && p != p.parent_path(); p = p.parent_path()) {
      if (!fs::exists(p, ec)) continue;
      if (!fs::is_directory(p, ec)) throw sim::Error(cache_dir.string(), "--cache: " + p.string() + " is a file, not a folder");
      break;
    }
  }
  std::string key = "v2 ";  // v2: the file ends with a CRC-32
  key += std::to_string(config.render_width) + "x" + std::to_string(config.render_height) + " " + config.classes + " sizes";
  for (const auto& [w, h] : config.sizes) key += " " + std::to_string(w) + "x" + std::to_string(h);
  for (const fs::path& b : buildings) {
    // The folder's path and its building.json's time and size: a regenerated building misses the cache.
    std::error_code ec;
    const fs::path j = b / "building.json";
    const auto t = fs::last_write_time(j, ec).time_since_epoch().count();
    const auto n = fs::file_size(j, ec);
    key += " ";
    key += fs::weakly_canonical(b).string();
    key += '@';
    key += std::to_string(t);
    key += ':';
    key += std::to_string(ec ? 0 : n);
  }
  char name[64];
  std::snprintf(name, sizeof name, "pset-%016llx.bin", static_cast<unsigned long long>(fnv1a(key)));
  const fs::path file = cache_dir / name;
  PanoramaSet set;
  if (fs::exists(file)) {
    if (read_cache(file, key, set)) return set;
    std::fprintf(stderr, "toponav: warning: %s unreadable; rendering again\n", file.c_str());
    set = {};
  }
  set = render_panorama_set(buildings, config, progress);
  fs::create_directories(cache_dir);
  write_cache(file, key, set);
  return set;
}

}  // namespace toponav::engine
