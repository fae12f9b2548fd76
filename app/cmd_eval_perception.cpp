// toponav eval-perception: the room classifier scored on the panoramas of every included,
// labelled viewpoint of a building set (the paper's class-averaged top-1 / top-5), with the
// per-class accuracy and confusion matrix drawn beside the JSON.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "core/output_path.h"
#include "app/perception_report.h"
#include "sim/building_io.h"
#include "app/resources.h"
#include "engine/same_room_eval.h"
#include "engine/learned_perception.h"
#include "engine/room_classifier_input.h"
#include "engine/view_features.h"
#include "app/view_scores.h"
#include "models/weights_io.h"
#include "models/error.h"
#include "models/parallel.h"

namespace toponav::app {
namespace fs = std::filesystem;

int cmd_eval_perception(const EvalPerceptionArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  toponav::check_output_file(a.out, toponav::OutputKind::kJson);
  toponav::check_output_file(score_image_paths(a.out).first, toponav::OutputKind::kPng);
  toponav::check_output_file(score_image_paths(a.out).second, toponav::OutputKind::kPng);
  fs::path weights = a.weights.empty() ? resources_dir() / "models" : fs::path(a.weights);
  if (fs::is_directory(weights)) weights /= engine::kRoomClassifierFile;
  const models::RoomClassifier model = models::RoomClassifier::load(weights);
  if (a.out.empty()) throw sim::Error("--out", "missing");
  if (a.threads < 1) throw sim::Error("--threads", "at least 1");
  models::set_num_threads(a.threads);
  const auto& mc = model.config();

  engine::PanoramaSetConfig dc = engine::panorama_set_config(mc);
  dc.textures = furniture_textures();
  dc.render.threads = a.threads;
  const bool tty = !a.quiet && ::isatty(2);
  const engine::PanoramaSet set = engine::cached_panorama_set(a.cache, sim::list_building_folders(a.buildings), dc, [&](int d, int n) {
    if (tty) std::fprintf(stderr, "\reval-perception: rendering %d/%d buildings", d, n);
    if (tty && d == n) std::fprintf(stderr, "\n");
  });
  const models::RoomScores s = models::score_room_classifier(model, set.images.front());
  std::string same_room_line;

  nlohmann::json j = scores_json(s, mc.classes);
  // same_room_accuracy: the same-room classifier stored beside the room classifier, on balanced
  // pairs of these panoramas (the eval-localizer protocol); null when there is none that reads
  // this classifier's features.
  const fs::path same_room_file = weights.parent_path() / engine::kSameRoomFile;
  j["same_room_accuracy"] = nullptr;
  j["same_room_weights"] = nullptr;
  if (fs::exists(same_room_file)) {
    const models::SameRoomNet net = models::SameRoomNet::load(same_room_file);
    bool matches = net.config().feature_dim == model.feature_dim();
    if (!matches)
      std::fprintf(stderr, "eval-perception: same_room_accuracy is null: %s reads %d features per camera, %s gives %d\n",
                   same_room_file.string().c_str(), net.config().feature_dim, weights.string().c_str(), model.feature_dim());
    try {
      if (matches) models::check_feature_source(net, same_room_file, weights);
    } catch (const models::Error& e) {
      matches = false;
      std::fprintf(stderr, "eval-perception: same_room_accuracy is null: %s\n", e.what());
    }
    if (matches) {
      int used = 0;
      const models::PairSet pairs = engine::camera_pairs(model, set, sim::list_building_folders(a.buildings),
                                                 engine::evaluation_sampling(), 0, &used);
      const engine::PairScores ps = engine::score_pairs(net, pairs);
      j["same_room_accuracy"] = ps.accuracy;
      j["same_room_pairs"] = pairs.pairs.size();
      j["same_room_weights"] = fs::weakly_canonical(same_room_file).string();
      char line[96];
      std::snprintf(line, sizeof line, ", same-room %.1f %% on %zu pairs", ps.accuracy, pairs.pairs.size());
      same_room_line = line;
    }
  }
  // view_top1: the view model stored beside the classifier, on every candidate of these
  // panoramas (the share whose top class is the room type of the candidate's viewpoint).
  const fs::path view_file = weights.parent_path() / engine::kViewModelFile;
  for (const char* k : {"view_top1", "view_top1_other_room", "view_candidates", "view_other_room_candidates", "view_weights"}) j[k] = nullptr;
  if (fs::exists(view_file)) {
    const models::ViewNet net = models::ViewNet::load(view_file);
    try {
      models::check_feature_source(net.feature_source(), view_file, weights);
      engine::ViewSampleOptions so;
      so.fine = engine::reads_fine_rows(net, model.feature_dim(), model.config().fine_dim(), view_file.string());
      const ViewScores v = score_views(net, engine::view_samples(model, set, sim::list_building_folders(a.buildings), net.classes(), so));
      j["view_top1"] = v.top1;
      j["view_top1_other_room"] = v.top1_other_room;
      j["view_candidates"] = v.candidates;
      j["view_other_room_candidates"] = v.other_room_candidates;
      j["view_weights"] = fs::weakly_canonical(view_file).string();
      char line[128];
      std::snprintf(line, sizeof line, ", views %.1f %% (into another room %.1f %%) of %d candidates", v.top1, v.top1_other_room,
                    v.candidates);
      same_room_line += line;
    } catch (const models::Error& e) {
      std::fprintf(stderr, "eval-perception: view_top1 is null: %s\n", e.what());
    }
  }
  j["buildings"] = set.building_ids.size();
  j["building_ids"] = set.building_ids;
  j["panoramas"] = set.images.front().size();
  j["classes"] = mc.classes;
  nlohmann::json dropped = nlohmann::json::object();
  for (const auto& [code, n] : set.dropped) dropped[std::string(1, code)] = n;
  j["excluded"] = dropped;  // labelled viewpoints of codes the model does not predict: not scored
  j["weights"] = fs::weakly_canonical(weights).string();
  j["input_size"] = std::to_string(mc.width) + "x" + std::to_string(mc.height);
  j["implementation"] = "room_classifier";
  const auto [pc, cm] = write_score_images(s, mc.classes, a.out, "room classifier on " + fs::path(a.buildings).filename().string());
  write_json_file_atomically(j, a.out);
  std::printf("room classifier: class-averaged top-1 %.1f %%, top-5 %.1f %%%s (%d panoramas, %zu buildings, %.0f s) -> %s, %s, %s\n",
              s.class_avg_top1(), s.class_avg_top5(), same_room_line.c_str(), set.images.front().size(), set.building_ids.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), a.out.c_str(),
              pc.filename().c_str(), cm.filename().c_str());
  return 0;
}

}  // namespace toponav::app
