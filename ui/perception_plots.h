#pragma once
/// @file
/// @brief Pictures of room-classifier training and evaluation: loss curve, per-class accuracy
/// bars and the row-normalised confusion matrix (OpenCV, BGR images).
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace toponav::ui {

/// @brief Loss per batch (thin, light; may be empty) and one value per epoch (thick: by default
/// the epoch's mean) against epochs; `x_label` and `point_label` rename the two for other units (e.g. a
/// validation loss every 100 iterations).
cv::Mat draw_loss_curve(const std::vector<float>& batch_loss, const std::vector<float>& epoch_loss,
                        const std::string& title, const std::string& x_label = "epoch",
                        const std::string& point_label = "epoch mean");

/// @brief One pair of bars (top-1, top-5, percent) per class, labelled "<code> <name> (n)".
cv::Mat draw_per_class_accuracy(const std::string& codes, const std::vector<double>& top1,
                                const std::vector<double>& top5, const std::vector<int>& count,
                                const std::string& title);

/// @brief Confusion matrix, each row normalised to its count (true class down, predicted across;
/// `columns` and `rows` name the axes for other uses, e.g. goal type vs the type stopped in).
cv::Mat draw_confusion_matrix(const std::string& codes, const std::vector<std::vector<int>>& confusion,
                              const std::string& title, const std::string& columns = "predicted ->",
                              const std::string& rows = "rows: true class");

}  // namespace toponav::ui
