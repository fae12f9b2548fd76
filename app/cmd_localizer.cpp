// toponav train localizer / eval-localizer: the same-room classifier on the shipped room
// classifier's features (engine/learned_perception.h, models/same_room.h).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "ui/image_output.h"
#include "app/perception_report.h"
#include "sim/building_io.h"
#include "app/resources.h"
#include "core/atomic_file.h"
#include "core/output_path.h"
#include "engine/same_room_eval.h"
#include "engine/learned_perception.h"
#include "engine/room_classifier_data.h"
#include "engine/same_room_data.h"
#include "models/weights_io.h"
#include "sim/error.h"

namespace toponav::app {
namespace fs = std::filesystem;
namespace {

fs::path classifier_path(const std::string& given) {
  return given.empty() ? resources_dir() / "models" / engine::kRoomClassifierFile : fs::path(given);
}

/// Features of every viewpoint of the classifier's panorama set (engine/room_classifier_data.h:
/// the same renders, and with `cache` the same cache, as `train perception`), and balanced pairs
/// of each building.
models::PairSet extract(const models::RoomClassifier& cnn, const std::vector<fs::path>& dirs, const std::string& cache,
                        const engine::PairSampling& sampling, uint64_t seed, const char* what, int* buildings_used,
                        bool quiet = false) {
  engine::PanoramaSetConfig pc = engine::panorama_set_config(cnn.config());
  pc.textures = furniture_textures();
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto progress = [&](int done, int total) {
    if (!quiet) std::fprintf(stderr, "%s: panoramas of building %d/%d (%.0f s)\n", what, done, total, seconds());
  };
  const engine::PanoramaSet ps =
      cache.empty() ? engine::render_panorama_set(dirs, pc, progress) : engine::cached_panorama_set(cache, dirs, pc, progress);
  models::PairSet set = engine::camera_pairs(cnn, ps, dirs, sampling, seed, buildings_used);
  if (!quiet) std::fprintf(stderr, "%s: features of %d panoramas (%.0f s)\n", what, ps.images.front().size(), seconds());
  return set;
}

/// The loss per epoch as a line plot (white background, axes from 0 to the largest loss).
cv::Mat loss_plot(const std::vector<float>& curve, const std::string& title) {
  const int w = 640, h = 360, l = 60, r = 20, t = 40, btm = 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const float top = std::max(1e-6f, *std::max_element(curve.begin(), curve.end()));
  auto px = [&](size_t i, float v) {
    const double x = curve.size() > 1 ? static_cast<double>(i) / static_cast<double>(curve.size() - 1) : 0.0;
    return cv::Point(l + static_cast<int>(x * (w - l - r)), h - btm - static_cast<int>(v / top * (h - t - btm)));
  };
  cv::line(img, {l, h - btm}, {w - r, h - btm}, cv::Scalar(0, 0, 0), 1);
  cv::line(img, {l, t}, {l, h - btm}, cv::Scalar(0, 0, 0), 1);
  for (size_t i = 1; i < curve.size(); ++i) cv::line(img, px(i - 1, curve[i - 1]), px(i, curve[i]), cv::Scalar(200, 80, 20), 2, cv::LINE_AA);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", top);
  cv::putText(img, buf, {5, t + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, "0", {40, h - btm + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(buf, sizeof buf, "epoch (1..%zu)", curve.size());
  cv::putText(img, buf, {w / 2 - 50, h - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, title, {l, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return img;
}

struct PoseInputRun {
  models::PoseInput pose;
  fs::path out;
};

fs::path with_suffix(const fs::path& p, const std::string& suffix) {
  return p.parent_path() / (p.stem().string() + suffix);
}

}  // namespace

int cmd_train_localizer(const TrainArgs& a) {
  const std::vector<fs::path> dirs = sim::list_building_folders(a.buildings);
  const auto pose = models::parse_pose_input(a.pose);
  if (!pose) throw sim::Error("--pose", "'" + a.pose + "' is not none | raw | fourier");
  std::vector<PoseInputRun> runs = {{*pose, fs::path(a.out)}};
  if (a.variants)
    for (models::PoseInput p : {models::PoseInput::kNone, models::PoseInput::kRaw, models::PoseInput::kFourier})
      if (p != *pose) runs.push_back({p, with_suffix(a.out, "." + models::pose_input_name(p) + fs::path(a.out).extension().string())});
  for (const PoseInputRun& run : runs) {  // every file this run writes, checked before any work
    toponav::check_output_file(run.out, toponav::OutputKind::kWeights);
    toponav::check_output_file(with_suffix(run.out, "_loss.png"), toponav::OutputKind::kPng);
  }
  const fs::path cnn_file = classifier_path(a.classifier);
  const models::RoomClassifier cnn = models::RoomClassifier::load(cnn_file);
  const uint32_t source = models::weights_checksum(cnn_file);  // recorded in every file written
  engine::PairSampling sampling;
  sampling.per_class = 300;
  sampling.far_share = 0.25;  // some far negatives, so pairs beyond 10 m are scored as different
  const bool quiet = a.perception.quiet;
  const models::PairSet data = extract(cnn, dirs, a.perception.cache, sampling, a.seed, "train localizer", nullptr, quiet);
  if (!quiet)
    std::fprintf(stderr, "train localizer: %zu cameras, %zu balanced pairs from %zu buildings; features of %s\n",
               data.positions.size(), data.pairs.size(), dirs.size(), cnn_file.filename().string().c_str());
  for (const PoseInputRun& run : runs) {
    models::SameRoomConfig c;
    c.feature_dim = cnn.feature_dim();
    c.pose = run.pose;
    c.appearance_dim = a.appearance == "off" ? 0 : engine::kAppearanceDim;
    models::SameRoomTraining opt;
    opt.seed = a.seed;
    std::vector<float> curve;
    const auto t0 = std::chrono::steady_clock::now();
    models::SameRoomNet net = models::train_same_room(data, c, opt, &curve, [&](int epoch, float loss) {
      if (!quiet)
        std::fprintf(stderr, "train localizer [%s pose]: epoch %d/%d  BCE %.4f\n", models::pose_input_name(run.pose).c_str(),
                     epoch + 1, opt.epochs, loss);
    });
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    net.set_feature_source(source);
    net.save(run.out);
    const fs::path png = with_suffix(run.out, "_loss.png");
    ui::write_png_atomically(loss_plot(curve, "same-room BCE per epoch (" + models::pose_input_name(run.pose) + " pose" +
                                              (c.appearance_dim ? " and colours" : "") + ", seed " + std::to_string(a.seed) + ")"),
                         png);
    std::fprintf(stderr, "train localizer: train accuracy %.1f %%, %.1f s -> %s, %s\n", 100.0 * models::pair_accuracy(net, data),
                 secs, run.out.string().c_str(), png.string().c_str());
  }
  return 0;
}

int cmd_eval_localizer(const EvalLocalizerArgs& a) {
  toponav::refuse_same_output({{"--out", a.out}, {"--append-md", a.append_md}});
  toponav::check_output_file(a.out, toponav::OutputKind::kJson);
  if (!a.append_md.empty()) toponav::check_output_file(a.append_md, toponav::OutputKind::kMarkdown);
  const std::vector<fs::path> dirs = sim::list_building_folders(a.buildings);
  std::vector<fs::path> weights;
  if (a.weights.empty()) weights.push_back(resources_dir() / "models" / engine::kSameRoomFile);
  for (const std::string& w : a.weights) weights.push_back(w);
  std::vector<models::SameRoomNet> nets;
  for (const fs::path& w : weights) nets.push_back(models::SameRoomNet::load(w));
  const fs::path cnn_file = classifier_path(a.classifier);
  const models::RoomClassifier cnn = models::RoomClassifier::load(cnn_file);
  for (size_t i = 0; i < nets.size(); ++i)
    if (nets[i].config().feature_dim != cnn.feature_dim())
      throw sim::Error(weights[i].string(), "expects " + std::to_string(nets[i].config().feature_dim) +
                                                " features per camera, " + cnn_file.string() + " gives " +
                                                std::to_string(cnn.feature_dim()));
  for (size_t i = 0; i < nets.size(); ++i) models::check_feature_source(nets[i], weights[i], cnn_file);
  const engine::PairSampling sampling = engine::evaluation_sampling();  // same floor, within 10 m, balanced
  int used = 0;
  const models::PairSet data = extract(cnn, dirs, a.cache, sampling, a.seed, "eval localizer", &used);
  nlohmann::json j;
  j["buildings"] = used;
  j["pairs"] = data.pairs.size();
  j["protocol"] = "balanced same-room / different-room pairs of labelled viewpoints on the same floor within 10 m";
  j["classifier"] = cnn_file.filename().string();
  nlohmann::json variants = nlohmann::json::array();
  for (size_t i = 0; i < nets.size(); ++i) {
    const engine::PairScores sc = engine::score_pairs(nets[i], data);
    const double acc = sc.accuracy;
    nlohmann::json v;
    v["weights"] = weights[i].filename().string();
    v["pose"] = models::pose_input_name(nets[i].config().pose);
    v["appearance"] = nets[i].config().appearance_dim > 0;
    v["accuracy"] = acc;
    v["same_room_recall"] = sc.same_room_recall;
    v["different_room_recall"] = sc.different_room_recall;
    variants.push_back(v);
    std::printf("%-28s %-8s accuracy %.2f %%  (same %.1f %%, different %.1f %%)  on %zu pairs\n",
                weights[i].filename().string().c_str(), v["pose"].get<std::string>().c_str(), acc,
                v["same_room_recall"].get<double>(), v["different_room_recall"].get<double>(), data.pairs.size());
  }
  j["same_room_accuracy"] = variants.empty() ? 0.0 : variants[0]["accuracy"].get<double>();
  j["variants"] = variants;
  write_json_file_atomically(j, a.out);
  if (!a.append_md.empty()) {
    std::ostringstream md;
    md << "\n### Same-room classifier (" << used << " test buildings, " << data.pairs.size() << " pairs)\n\n"
       << "Balanced same-room / different-room pairs of viewpoints on the same floor within 10 m; features from "
       << cnn_file.filename().string() << ".\n\n"
       << "| variant | weights | accuracy % | same-room recall % | different-room recall % |\n|---|---|---|---|---|\n";
    char buf[256];
    for (const auto& v : variants) {
      const std::string pose = v["pose"].get<std::string>() == "none" ? "no pose" : v["pose"].get<std::string>() + " pose";
      std::snprintf(buf, sizeof buf, "| %s%s | %s | %.1f | %.1f | %.1f |\n", pose.c_str(),
                    v["appearance"].get<bool>() ? ", colours" : "",
                    v["weights"].get<std::string>().c_str(), v["accuracy"].get<double>(),
                    v["same_room_recall"].get<double>(), v["different_room_recall"].get<double>());
      md << buf;
    }
    md << "\nCommand: `" << a.command_line << "`\n";
    toponav::append_file_atomically(a.append_md, md.str());
  }
  return 0;
}

}  // namespace toponav::app
