#pragma once
/// @file
/// @brief Shared by `train perception` and `eval-perception`: size parsing, the scores as JSON
/// (DESIGN.md keys), pictures beside a JSON file, atomic JSON writes.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "ui/image_output.h"
#include "ui/perception_plots.h"
#include "engine/room_classifier_data.h"
#include "models/room_classifier_training.h"
#include "sim/error.h"
#include "sim/json_file.h"
#include "sim/region_codes.h"

namespace toponav::app {

/// Atomic JSON with indent 2 (sim/json_file.h), creating the folder.
inline void write_json_file_atomically(const nlohmann::json& j, const std::filesystem::path& out) {
  sim::write_json_atomically(out, j, 2);  // creates the folder
}

/// The DESIGN.md keys of `eval-perception` (rates in percent, unrounded) plus details.
inline nlohmann::json scores_json(const models::RoomScores& s, const std::string& classes) {
  nlohmann::json per_class = nlohmann::json::object();
  for (size_t c = 0; c < classes.size(); ++c) {
    nlohmann::json row = nlohmann::json::object();
    for (size_t k = 0; k < classes.size(); ++k)
      if (s.confusion[c][k]) row[std::string(1, classes[k])] = s.confusion[c][k];
    per_class[std::string(1, classes[c])] = {
        {"name", std::string(sim::region_code_name(classes[c]))},
        {"count", s.count[c]},
        {"top1", s.count[c] ? nlohmann::json(100.0 * s.top1[c] / s.count[c]) : nlohmann::json(nullptr)},
        {"top5", s.count[c] ? nlohmann::json(100.0 * s.top5[c] / s.count[c]) : nlohmann::json(nullptr)},
        {"predicted", row}};
  }
  return {{"class_avg_top1", s.class_avg_top1()}, {"class_avg_top5", s.class_avg_top5()},
          {"top1", s.overall_top1()}, {"per_class", per_class}};
}

/// <stem>.per_class.png and <stem>.confusion.png beside `json_path` (write_score_images' files).
inline std::pair<std::filesystem::path, std::filesystem::path> score_image_paths(const std::filesystem::path& json_path) {
  std::filesystem::path stem = json_path;
  stem.replace_extension();
  return {stem.string() + ".per_class.png", stem.string() + ".confusion.png"};
}

/// Writes <stem>.per_class.png and <stem>.confusion.png beside `json_path`; returns their names.
inline std::pair<std::filesystem::path, std::filesystem::path> write_score_images(const models::RoomScores& s,
                                                                                  const std::string& classes,
                                                                                  const std::filesystem::path& json_path,
                                                                                  const std::string& title) {
  std::vector<double> t1, t5;
  for (size_t c = 0; c < classes.size(); ++c) {
    t1.push_back(s.count[c] ? 100.0 * s.top1[c] / s.count[c] : 0.0);
    t5.push_back(s.count[c] ? 100.0 * s.top5[c] / s.count[c] : 0.0);
  }
  char head[160];
  std::snprintf(head, sizeof head, "%s: class-avg top-1 %.1f, top-5 %.1f", title.c_str(), s.class_avg_top1(),
                s.class_avg_top5());
  const auto [pc, cm] = score_image_paths(json_path);
  ui::write_png_atomically(ui::draw_per_class_accuracy(classes, t1, t5, s.count, head), pc);
  ui::write_png_atomically(ui::draw_confusion_matrix(classes, s.confusion, head), cm);
  return {pc, cm};
}

}  // namespace toponav::app
