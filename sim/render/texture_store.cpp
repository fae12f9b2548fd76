#include "sim/render/texture_store.h"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/furniture/cache.h"

namespace toponav::sim {
namespace fs = std::filesystem;

TextureStore::TextureStore(fs::path furniture_root) : furniture_root_(std::move(furniture_root)) {}

fs::path TextureStore::file_of(const std::string& key) const {
  if (key.empty()) return {};
  if (const fs::path f = furniture_texture_file(furniture_root_, key); !f.empty())
    return furniture_root_.empty() ? fs::path() : f;  // no furniture root: never a relative path
  const fs::path p(key);
  return p.is_absolute() ? p : fs::path();
}

const TextureImage* TextureStore::find(const std::string& key) {
  if (key.empty()) return nullptr;
  std::lock_guard<std::mutex> lock(mu_);
  if (const auto it = images_.find(key); it != images_.end()) return it->second.get();
  std::unique_ptr<TextureImage> img;
  const fs::path file = file_of(key);
  std::error_code ec;  // imread itself would print OpenCV's own warning for a missing file
  const cv::Mat bgr = file.empty() || !fs::is_regular_file(file, ec) ? cv::Mat() : cv::imread(file.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) {
    std::fprintf(stderr, "toponav: warning: texture %s not found (%s); drawn without it\n", key.c_str(),
                 file.empty() ? "unknown kind of key" : file.string().c_str());
  } else {
    img = std::make_unique<TextureImage>();
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    img->width = rgb.cols;
    img->height = rgb.rows;
    img->rgb.assign(rgb.data, rgb.data + rgb.total() * 3);  // imread's Mat is continuous
  }
  const TextureImage* out = img.get();
  images_.emplace(key, std::move(img));
  return out;
}

}  // namespace toponav::sim
