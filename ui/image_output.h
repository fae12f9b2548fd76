#pragma once
/// @file
/// @brief Turning rendered buffers into images and writing PNGs atomically (shared by the
/// subcommands that write pictures; header-only).
#include <algorithm>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <string_view>
#include <vector>
#include <system_error>

#include "core/atomic_file.h"
#include "sim/error.h"
#include "sim/render/panorama_renderer.h"
#include "ui/palette.h"

namespace toponav::ui {

/// @brief The RGB buffer as an 8-bit BGR image.
inline cv::Mat rgb_image(const sim::RenderOutput& r) {
  cv::Mat rgb(r.height, r.width, CV_8UC3, const_cast<uint8_t*>(r.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

/// @brief Depth colour-mapped (turbo: near blue, far red) over 0 .. the 98th percentile of hit
/// depths (at least 1 m; one long corridor would otherwise squash every room into one colour);
/// farther hits saturate, misses are black.
inline cv::Mat depth_image(const sim::RenderOutput& r) {
  std::vector<float> hits;
  for (float d : r.depth)
    if (d != sim::kDepthMiss) hits.push_back(d);
  float far = 1.0f;
  if (!hits.empty()) {
    auto at = hits.begin() + static_cast<std::ptrdiff_t>(0.98 * static_cast<double>(hits.size() - 1));
    std::nth_element(hits.begin(), at, hits.end());
    far = std::max(far, *at);
  }
  cv::Mat grey(r.height, r.width, CV_8UC1), miss(r.height, r.width, CV_8UC1);
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const float d = r.depth[r.index(x, y)];
      grey.at<uint8_t>(y, x) = static_cast<uint8_t>(std::clamp(d / far, 0.0f, 1.0f) * 255.0f + 0.5f);
      miss.at<uint8_t>(y, x) = d == sim::kDepthMiss ? 255 : 0;
    }
  cv::Mat out;
  cv::applyColorMap(grey, out, cv::COLORMAP_TURBO);
  out.setTo(cv::Scalar(0, 0, 0), miss);
  return out;
}

/// @brief An id buffer (region or object ids) coloured by ui::id_color; -1 is black.
inline cv::Mat id_image(const std::vector<int>& ids, int width, int height) {
  cv::Mat out(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const ui::Rgb c = ui::id_color(ids[static_cast<size_t>(y) * width + x]);
      out.at<cv::Vec3b>(y, x) = cv::Vec3b(c.b, c.g, c.r);
    }
  return out;
}

/// @brief Writes `image` as a PNG at `out` atomically (core/atomic_file.h: a temp file in the
/// same folder, then rename). Creates missing parent folders. Encoded in memory first (the same
/// bytes cv::imwrite writes), so a full disk is reported by the file writer in one line naming
/// `out` and the reason, not by libpng's own "libpng error: Write Error" on stderr.
/// @throws Error naming `out` on failure; no temp file is left behind
inline void write_png_atomically(const cv::Mat& image, const std::filesystem::path& out) {
  std::vector<uchar> png;
  bool ok = false;
  std::string why;
  try {
    ok = cv::imencode(".png", image, png);
  } catch (const cv::Exception& e) {
    why = std::string(": ") + e.what();
  }
  if (!ok) throw sim::Error(out.string(), "cannot encode PNG" + why);
  toponav::write_file_atomically(out, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace toponav::ui
