#include "ui/result_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace toponav::ui {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kText(30, 30, 30), kGrid(225, 225, 225), kAxis(90, 90, 90);
/// Series colours (BGR): blue, orange, green, purple — distinct for colour-blind readers too.
const cv::Scalar kSeries[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {189, 103, 148}};

cv::Size text_size(const std::string& s, double scale, int thick = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thick, &base);
}

void text(cv::Mat& m, const std::string& s, cv::Point p, double scale, const cv::Scalar& c, int thick = 1) {
  cv::putText(m, s, p, kFont, scale, c, thick, cv::LINE_AA);
}

}  // namespace

BarChart draw_bar_chart(const std::string& title, const std::vector<std::string>& categories,
                        const std::vector<BarSeries>& series, const std::string& y_label, double y_max) {
  BarChart chart;
  const int n = static_cast<int>(categories.size()), s = std::max<int>(1, static_cast<int>(series.size()));
  const int bar_w = s == 1 ? 34 : 24, group_w = s * bar_w + 26;
  int label_w = 0;
  for (const auto& c : categories) label_w = std::max(label_w, text_size(c, 0.45).width);
  const int group = std::max(group_w, label_w + 10);
  const int left = 70, right = 24, top = 70, plot_h = 300, bottom = 64;
  int legend_w = 12;
  for (const BarSeries& bs : series) legend_w += 39 + text_size(bs.name, 0.45).width;
  // wide enough for the bars, the title and the legend: nothing is cut at the edge
  const int width = std::max({520, left + n * group + right, text_size(title, 0.62).width + 24, legend_w}),
            height = top + plot_h + bottom;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  chart.baseline_y = top + plot_h, chart.top_y = top;
  text(img, title, {12, 28}, 0.62, kText, 1);
  // legend
  int lx = 12;
  for (int k = 0; k < static_cast<int>(series.size()); ++k) {
    cv::rectangle(img, cv::Rect(lx, 40, 14, 14), kSeries[k % 4], cv::FILLED);
    text(img, series[static_cast<size_t>(k)].name, {lx + 19, 52}, 0.45, kText);
    lx += 19 + text_size(series[static_cast<size_t>(k)].name, 0.45).width + 20;
  }
  // y axis, gridlines every fifth of y_max
  const double ymax = y_max > 0 ? y_max : 1.0;
  auto y_of = [&](double v) { return top + plot_h - static_cast<int>(std::lround(std::clamp(v, 0.0, ymax) / ymax * plot_h)); };
  for (int g = 0; g <= 5; ++g) {
    const double v = ymax * g / 5.0;
    const int y = y_of(v);
    cv::line(img, {left, y}, {width - right, y}, g == 0 ? kAxis : kGrid, 1);
    char t[16];
    std::snprintf(t, sizeof t, "%g", std::round(v * 10) / 10);
    text(img, t, {left - 8 - text_size(t, 0.4).width, y + 4}, 0.4, kText);
  }
  cv::line(img, {left, top}, {left, top + plot_h}, kAxis, 1);
  // the y label, rotated: drawn on its own image and turned
  {
    const cv::Size ts = text_size(y_label, 0.45);
    cv::Mat label(ts.height + 8, ts.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    text(label, y_label, {2, ts.height + 2}, 0.45, kText);
    cv::Mat turned;
    cv::rotate(label, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, top + plot_h / 2 - turned.rows / 2);
    if (turned.rows + y0 <= img.rows && turned.cols + 6 <= left) turned.copyTo(img(cv::Rect(6, y0, turned.cols, turned.rows)));
  }
  chart.bars.assign(series.size(), std::vector<cv::Rect>(static_cast<size_t>(n)));
  for (int c = 0; c < n; ++c) {
    const int gx = left + c * group + (group - s * bar_w) / 2;
    for (int k = 0; k < static_cast<int>(series.size()); ++k) {
      const BarSeries& bs = series[static_cast<size_t>(k)];
      const double v = static_cast<size_t>(c) < bs.values.size() ? bs.values[static_cast<size_t>(c)] : NAN;
      if (!std::isfinite(v)) continue;
      const int x = gx + k * bar_w, y = y_of(v);
      const cv::Rect r(x + 2, y, bar_w - 4, std::max(1, top + plot_h - y));
      cv::rectangle(img, r, kSeries[k % 4], cv::FILLED);
      chart.bars[static_cast<size_t>(k)][static_cast<size_t>(c)] = r;
      char t[16];
      std::snprintf(t, sizeof t, v >= 10 || v == 0 ? "%.0f" : "%.1f", v);
      const cv::Size ts = text_size(t, 0.35);
      text(img, t, {x + bar_w / 2 - ts.width / 2, y - 4}, 0.35, kText);
    }
    const std::string& name = categories[static_cast<size_t>(c)];
    const cv::Size ts = text_size(name, 0.45);
    const int cx = left + c * group + group / 2;
    text(img, name, {cx - ts.width / 2, top + plot_h + 20}, 0.45, kText);
    chart.category_labels.push_back(cv::Rect(cx - ts.width / 2, top + plot_h + 20 - ts.height, ts.width, ts.height));
    if (!series.empty() && static_cast<size_t>(c) < series[0].counts.size()) {
      std::string counts = "n=" + std::to_string(series[0].counts[static_cast<size_t>(c)]);
      for (size_t k = 1; k < series.size(); ++k)
        if (static_cast<size_t>(c) < series[k].counts.size() && series[k].counts[static_cast<size_t>(c)] != series[0].counts[static_cast<size_t>(c)])
          counts += "/" + std::to_string(series[k].counts[static_cast<size_t>(c)]);
      const cv::Size cs = text_size(counts, 0.35);
      text(img, counts, {cx - cs.width / 2, top + plot_h + 38}, 0.35, cv::Scalar(110, 110, 110));
    }
  }
  chart.image = img;
  return chart;
}

}  // namespace toponav::ui
