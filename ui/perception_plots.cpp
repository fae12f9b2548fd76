#include "ui/perception_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "sim/region_codes.h"

namespace toponav::ui {
namespace {

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kBlue(200, 120, 40), kOrange(40, 150, 240);

void text(cv::Mat& m, const std::string& s, cv::Point p, double scale = 0.45, const cv::Scalar& c = kInk, int thick = 1) {
  // Shrink a line that would run off the image (long titles).
  int base = 0;
  const int w = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base).width;
  if (p.x + w > m.cols - 4) scale *= static_cast<double>(m.cols - 4 - p.x) / w;
  cv::putText(m, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, c, thick, cv::LINE_AA);
}

}  // namespace

cv::Mat draw_loss_curve(const std::vector<float>& batch_loss, const std::vector<float>& epoch_loss, const std::string& title,
                        const std::string& x_label, const std::string& point_label) {
  const int W = 800, H = 420, l = 60, r = 20, t = 40, b = 50;
  cv::Mat m(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  text(m, title, {l, 25}, 0.55);
  if (epoch_loss.empty()) return m;
  const float top = std::max(batch_loss.empty() ? 0.0f : *std::max_element(batch_loss.begin(), batch_loss.end()),
                             *std::max_element(epoch_loss.begin(), epoch_loss.end())) * 1.05f;
  const double epochs = static_cast<double>(epoch_loss.size());
  const double per_epoch = static_cast<double>(batch_loss.size()) / epochs;  // 0 without per-batch values
  auto px = [&](double epoch) { return l + static_cast<int>(epoch / epochs * (W - l - r)); };
  auto py = [&](double v) { return t + static_cast<int>((1.0 - v / top) * (H - t - b)); };
  for (int k = 0; k <= 5; ++k) {
    const double v = top * k / 5.0;
    cv::line(m, {l, py(v)}, {W - r, py(v)}, kGrid);
    char s[32];
    std::snprintf(s, sizeof s, "%.2f", v);
    text(m, s, {5, py(v) + 4}, 0.4);
  }
  const int step = std::max(1, static_cast<int>(epochs / 10));
  for (int e = 0; e <= static_cast<int>(epochs); e += step) text(m, std::to_string(e), {px(e) - 5, H - b + 18}, 0.4);
  text(m, x_label, {W / 2 - 20 - 4 * (static_cast<int>(x_label.size()) - 5), H - 12}, 0.45);
  std::vector<cv::Point> pts;
  for (size_t i = 0; i < batch_loss.size(); ++i) pts.emplace_back(px((static_cast<double>(i) + 0.5) / per_epoch), py(batch_loss[i]));
  if (!pts.empty()) cv::polylines(m, pts, false, cv::Scalar(230, 190, 150), 1, cv::LINE_AA);
  pts.clear();
  for (size_t e = 0; e < epoch_loss.size(); ++e) pts.emplace_back(px(static_cast<double>(e) + 1.0), py(epoch_loss[e]));
  cv::polylines(m, pts, false, kBlue, 2, cv::LINE_AA);
  for (const auto& p : pts) cv::circle(m, p, 3, kBlue, cv::FILLED, cv::LINE_AA);
  cv::rectangle(m, {l, t}, {W - r, H - b}, kInk);
  const int label_x = W - 30 - 8 * static_cast<int>(point_label.size());
  if (!batch_loss.empty()) text(m, "per batch", {label_x - 90, t + 18}, 0.4, cv::Scalar(200, 150, 100));
  text(m, point_label, {label_x, t + 18}, 0.4, kBlue);
  return m;
}

cv::Mat draw_per_class_accuracy(const std::string& codes, const std::vector<double>& top1, const std::vector<double>& top5,
                                const std::vector<int>& count, const std::string& title) {
  const int n = static_cast<int>(codes.size());
  const int row = 22, l = 190, r = 60, t = 50, W = 760, H = t + n * row + 40;
  cv::Mat m(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  text(m, title, {10, 22}, 0.55);
  text(m, "top-1", {l, 42}, 0.45, kBlue), text(m, "top-5", {l + 60, 42}, 0.45, kOrange);
  auto px = [&](double pct) { return l + static_cast<int>(pct / 100.0 * (W - l - r)); };
  for (int k = 0; k <= 10; ++k) {
    cv::line(m, {px(k * 10), t}, {px(k * 10), t + n * row}, kGrid);
    if (k % 2 == 0) text(m, std::to_string(k * 10), {px(k * 10) - 8, t + n * row + 16}, 0.4);
  }
  for (int i = 0; i < n; ++i) {
    const int y = t + i * row;
    const auto k = static_cast<size_t>(i);
    char label[64];
    std::snprintf(label, sizeof label, "%c %s (%d)", codes[k], std::string(sim::region_code_name(codes[k])).c_str(), count[k]);
    text(m, label, {8, y + 15}, 0.42);
    cv::rectangle(m, {l, y + 3}, {px(top5[k]), y + row - 3}, kOrange, cv::FILLED);
    cv::rectangle(m, {l, y + 3}, {px(top1[k]), y + row - 3}, kBlue, cv::FILLED);
    char v[16];
    std::snprintf(v, sizeof v, "%.0f", top1[k]);
    text(m, v, {px(std::max(top1[k], top5[k])) + 4, y + 15}, 0.38);
  }
  return m;
}

cv::Mat draw_confusion_matrix(const std::string& codes, const std::vector<std::vector<int>>& confusion, const std::string& title,
                              const std::string& columns, const std::string& rows) {
  const int n = static_cast<int>(codes.size());
  const int cell = 26, l = 40, t = 60, W = l + n * cell + 20, H = t + n * cell + 40;
  cv::Mat m(H, std::max(W, 420), CV_8UC3, cv::Scalar(255, 255, 255));
  text(m, title, {10, 22}, 0.5);
  text(m, columns, {l, 42}, 0.4);
  for (int i = 0; i < n; ++i) {
    int total = 0;
    for (int v : confusion[static_cast<size_t>(i)]) total += v;
    text(m, std::string(1, codes[static_cast<size_t>(i)]), {12, t + i * cell + 18}, 0.5);
    text(m, std::string(1, codes[static_cast<size_t>(i)]), {l + i * cell + 8, t - 4}, 0.5);
    for (int j = 0; j < n; ++j) {
      const double f = total ? static_cast<double>(confusion[static_cast<size_t>(i)][static_cast<size_t>(j)]) / total : 0.0;
      const int shade = static_cast<int>(std::lround(255.0 * (1.0 - f)));
      const cv::Point p0(l + j * cell, t + i * cell);
      cv::rectangle(m, p0, p0 + cv::Point(cell, cell), cv::Scalar(255, shade, shade / 2 + 127 * (shade > 127)), cv::FILLED);
      cv::rectangle(m, p0, p0 + cv::Point(cell, cell), kGrid);
      if (f >= 0.05) {
        char v[8];
        std::snprintf(v, sizeof v, "%d", static_cast<int>(std::lround(100 * f)));
        text(m, v, p0 + cv::Point(3, 17), 0.33, f > 0.5 ? cv::Scalar(255, 255, 255) : kInk);
      }
    }
  }
  text(m, rows + ", normalised to 100; cells < 5 unlabelled", {l, t + n * cell + 25}, 0.4);
  return m;
}

}  // namespace toponav::ui
