#pragma once
/// @file
/// @brief Grouped bar charts of evaluation results (`toponav plot`): one group per category (goal
/// type, path length, floors, failure tag), one bar per run, drawn with OpenCV.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace toponav::ui {

/// @brief One run's values, one per category; NaN where the run has no entry of that category.
struct BarSeries {
  std::string name;
  std::vector<double> values;
  std::vector<int> counts;  //!< entries behind each value (printed under the group; empty: none)
};

/// @brief A drawn chart and where its parts landed (tests read them).
struct BarChart {
  cv::Mat image;                                //!< 8-bit BGR
  std::vector<std::vector<cv::Rect>> bars;      //!< [series][category], empty rect for NaN
  std::vector<cv::Rect> category_labels;        //!< per category, the label's box
  int baseline_y = 0, top_y = 0;                //!< px of the value 0 and of y_max
};

/// @brief Bars in [0, y_max] with a y axis in `y_label`, gridlines, each bar's value above it,
/// the category names under the groups (with "n = …" of the first series when counts are given)
/// and a legend of the series names.
BarChart draw_bar_chart(const std::string& title, const std::vector<std::string>& categories,
                        const std::vector<BarSeries>& series, const std::string& y_label, double y_max);

}  // namespace toponav::ui
