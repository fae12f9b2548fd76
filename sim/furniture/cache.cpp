#include "sim/furniture/cache.h"

#include <meshoptimizer.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/input_path.h"
#include "core/interrupt.h"
#include "sim/error.h"
#include "sim/furniture/catalogue.h"
#include "sim/furniture/simplify.h"
#include "sim/rng.h"
#include "sim/furniture/sh3f_model.h"
#include "sim/furniture/zip_archive.h"

namespace toponav::sim {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kFormatVersion = 1;

std::string hex16(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error(p.string(), "cannot open (" + toponav::open_failure(p) + ")");
  return {std::istreambuf_iterator<char>(in), {}};
}

/// Decodes a texture from the zip, fits it in max_px, stores it as PNG under its content hash.
std::string store_texture(const fs::path& root, int max_px, const std::string& bytes, const std::string& name) {
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  cv::Mat img = cv::imdecode(raw, cv::IMREAD_COLOR);
  if (img.empty()) {
    std::fprintf(stderr, "toponav: furniture cache: cannot decode texture %s; drawn without it\n", name.c_str());
    return "";
  }
  if (std::max(img.cols, img.rows) > max_px) {
    const double s = static_cast<double>(max_px) / std::max(img.cols, img.rows);
    cv::Mat small;
    cv::resize(img, small, cv::Size(std::max(1, static_cast<int>(img.cols * s + 0.5)),
                                    std::max(1, static_cast<int>(img.rows * s + 0.5))),
               0, 0, cv::INTER_AREA);
    img = small;
  }
  std::vector<uchar> png;
  cv::imencode(".png", img, png, {cv::IMWRITE_PNG_COMPRESSION, 9});
  const std::string data(png.begin(), png.end());
  const std::string file = hex16(hash64(data)) + ".png";
  const fs::path path = root / "textures" / file;
  if (!fs::exists(path)) toponav::write_file_atomically(path, data);
  return "furniture/" + file;
}

json info_json(const CachedModelInfo& m) {
  return {{"id", m.id}, {"name", m.name}, {"category", m.category}, {"catalogue", m.catalogue},
          {"creator", m.creator}, {"license", m.license}, {"width", m.width}, {"depth", m.depth},
          {"height", m.height}, {"elevation", m.elevation}, {"file", m.file},
          {"source_triangles", m.source_triangles}, {"triangles", m.triangles}};
}

}  // namespace

fs::path furniture_cache_dir(const FurnitureCacheConfig& cfg) {
  const auto files = catalogue_files(cfg.catalogue_dir);
  if (files.empty()) throw Error(cfg.catalogue_dir.string(), "no .sh3f furniture catalogue");
  // Library versions are part of the key: the cache's bytes are those this machine produces.
  std::string fp = "toponav furniture cache " + std::to_string(kFormatVersion) + "\nmeshoptimizer " +
                   std::to_string(MESHOPTIMIZER_VERSION) + "\nopencv " + CV_VERSION + "\nmax_triangles " +
                   std::to_string(cfg.max_triangles) + "\nmax_texture_px " + std::to_string(cfg.max_texture_px) + "\n";
  const std::set<std::string> ids(cfg.model_ids.begin(), cfg.model_ids.end());
  for (const std::string& id : ids) fp += "model " + id + "\n";
  for (const fs::path& f : files) {
    const ZipArchive zip(f);
    fp += "catalogue " + f.filename().string() + " " + std::to_string(fs::file_size(f)) + " " +
          hex16(hash64(zip.read("PluginFurnitureCatalog.properties"))) + "\n";
  }
  std::string name = "v";  // appended piecewise: GCC 12 flags "literal" + string with -Wrestrict
  name += std::to_string(kFormatVersion);
  name += '-';
  name += hex16(hash64(fp));
  return cfg.root / name;
}

FurnitureCacheIndex build_furniture_cache(const FurnitureCacheConfig& cfg,
                                          const std::function<void(int, int)>& progress) {
  const fs::path final_dir = furniture_cache_dir(cfg);
  std::error_code ec;
  fs::create_directories(cfg.root / "textures", ec);
  if (ec) throw Error((cfg.root / "textures").string(), "cannot create: " + ec.message());

  // Where each id lives: the first catalogue (in file-name order) listing it.
  struct Source {
    fs::path file;
    CatalogueEntry entry;
  };
  std::map<std::string, Source> sources;
  for (const fs::path& f : catalogue_files(cfg.catalogue_dir))
    for (const CatalogueEntry& e : read_sh3f_catalogue(f)) sources.emplace(e.id, Source{f, e});

  const std::set<std::string> ids(cfg.model_ids.begin(), cfg.model_ids.end());
  toponav::StagingDir staging(final_dir);
  const fs::path& tmp = staging.path();
  const toponav::InterruptNote note("nothing written but the textures of the models finished so far (kept for the next run)");
  FurnitureCacheIndex index;
  index.dir = final_dir;
  {
    std::map<fs::path, std::unique_ptr<ZipArchive>> zips;
    int done = 0;
    bool write_failed = false;  // a full disk is not a broken model: the cache must not be finished without it
    const TextureSink sink = [&](const std::string& bytes, const std::string& name) {
      try {
        return store_texture(cfg.root, cfg.max_texture_px, bytes, name);
      } catch (const toponav::Error&) {  // only the write throws one (OpenCV throws its own)
        write_failed = true;
        throw;
      }
    };
    for (const std::string& id : ids) {
      const auto it = sources.find(id);
      if (it == sources.end()) {
        index.missing.push_back(id);
      } else {
        auto& zip = zips[it->second.file];
        if (!zip) zip = std::make_unique<ZipArchive>(it->second.file);
        const CatalogueEntry& e = it->second.entry;
        FurnitureModel m;
        try {
          m = load_sh3f_model(*zip, e, sink);
        } catch (const Error& err) {  // one broken model must not cost the whole catalogue
          if (write_failed) throw;
          std::fprintf(stderr, "toponav: furniture cache: skipping %s: %s\n", id.c_str(), err.what());
          index.missing.push_back(id);
          if (progress) progress(++done, static_cast<int>(ids.size()));
          continue;
        }
        CachedModelInfo info;
        info.source_triangles = m.triangles.size();
        decimate(m, cfg.max_triangles);
        info.id = e.id;
        info.name = e.name;
        info.category = e.category;
        info.catalogue = e.catalogue;
        info.creator = e.creator;
        info.license = e.license;
        info.width = e.width;
        info.depth = e.depth;
        info.height = e.height;
        info.elevation = e.elevation;
        info.file = hex16(hash64(e.id)) + ".bin";
        info.triangles = m.triangles.size();
        toponav::write_file_atomically(tmp / info.file, encode_furniture_model(m));
        index.models.push_back(info);
      }
      if (progress) progress(++done, static_cast<int>(ids.size()));
    }
    json models = json::array();
    for (const auto& m : index.models) models.push_back(info_json(m));
    const json root = {{"version", kFormatVersion}, {"max_triangles", cfg.max_triangles},
                       {"max_texture_px", cfg.max_texture_px}, {"models", models}, {"missing", index.missing}};
    toponav::write_file_atomically(tmp / "index.json", root.dump(1) + "\n");
  }
  // Another process may have finished the same folder first: its bytes are ours, keep it.
  if (fs::exists(final_dir / "index.json")) return read_furniture_cache_index(final_dir);
  staging.commit();
  return index;
}

FurnitureCacheIndex read_furniture_cache_index(const fs::path& dir) {
  const fs::path file = dir / "index.json";
  FurnitureCacheIndex index;
  index.dir = dir;
  try {
    const json root = json::parse(slurp(file));
    if (root.value("version", 0) != kFormatVersion) throw Error(file.string(), "unsupported furniture cache version");
    for (const json& j : root.at("models")) {
      CachedModelInfo m;
      m.id = j.at("id").get<std::string>();
      m.name = j.value("name", "");
      m.category = j.value("category", "");
      m.catalogue = j.value("catalogue", "");
      m.creator = j.value("creator", "");
      m.license = j.value("license", "");
      m.width = j.at("width").get<double>();
      m.depth = j.at("depth").get<double>();
      m.height = j.at("height").get<double>();
      m.elevation = j.value("elevation", 0.0);
      m.file = j.at("file").get<std::string>();
      m.source_triangles = j.value("source_triangles", size_t{0});
      m.triangles = j.value("triangles", size_t{0});
      index.models.push_back(m);
    }
    index.missing = root.value("missing", std::vector<std::string>());
  } catch (const json::exception& e) {
    throw Error(file.string(), std::string("bad furniture cache index: ") + e.what());
  }
  return index;
}

FurnitureModel load_cached_model(const FurnitureCacheIndex& index, const CachedModelInfo& info) {
  const fs::path file = index.dir / info.file;
  FurnitureModel m = decode_furniture_model(slurp(file), file.string());
  m.id = info.id;
  return m;
}

fs::path furniture_texture_file(const fs::path& root, const std::string& key) {
  const std::string prefix = "furniture/";
  if (key.rfind(prefix, 0) != 0) return {};
  return root / "textures" / key.substr(prefix.size());
}

}  // namespace toponav::sim
