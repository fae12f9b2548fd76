// toponav train localizer / eval-localizer: the same-room classifier on the shipped room
// classifier's features (engine/learned_perception.h, models/same_room.h).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/image_output.h"
#include "app/resources.h"
#include "engine/learned_perception.h"
#include "engine/room_classifier_data.h"
#include "engine/same_room_data.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/rng.h"

namespace toponav::app {
namespace fs = std::filesystem;
namespace {

std::vector<fs::path> building_dirs(const std::string& root) {
  if (!fs::is_directory(root)) throw sim::Error(root, "not a folder of buildings");
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory() && e.path().filename().string()[0] != '.') dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  if (dirs.empty()) throw sim::Error(root, "no buildings");
  return dirs;
}

fs::path classifier_path(const std::string& given) {
  return given.empty() ? resources_dir() / "models" / engine::kRoomClassifierFile : fs::path(given);
}

/// Features of every viewpoint of the classifier's panorama set (engine/room_classifier_data.h:
/// the same renders, and with `cache` the same cache, as `train perception`), and balanced pairs
/// of each building.
models::PairSet extract(const models::RoomClassifier& cnn, const std::vector<fs::path>& dirs, const std::string& cache,
                        const engine::PairSampling& sampling, uint64_t seed, const char* what, int* buildings_used) {
  engine::PanoramaSetConfig pc;
  pc.sizes = {{cnn.config().width, cnn.config().height}};
  pc.classes = cnn.classes();
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto progress = [&](int done, int total) {
    std::fprintf(stderr, "%s: panoramas of building %d/%d (%.0f s)\n", what, done, total, seconds());
  };
  const engine::PanoramaSet ps =
      cache.empty() ? engine::render_panorama_set(dirs, pc, progress) : engine::cached_panorama_set(cache, dirs, pc, progress);
  const models::ImageSet& images = ps.images.front();
  const int n = images.size(), F = cnn.feature_dim();
  models::PairSet set;
  std::vector<float> feats(static_cast<size_t>(n) * F);
  constexpr int kBatch = 32;
  for (int i = 0; i < n; i += kBatch) {
    const int m = std::min(kBatch, n - i);
    models::Tensor batch({m, 3, images.height, images.width});
    for (int k = 0; k < m; ++k) images.write(i + k, batch, k);
    const models::RoomClassifierOutput out = cnn.forward(batch);
    std::copy(out.features.data.begin(), out.features.data.end(), feats.begin() + static_cast<long>(i) * F);
  }
  std::fprintf(stderr, "%s: features of %d panoramas (%.0f s)\n", what, n, seconds());
  set.features = models::Tensor::from({n, F}, std::move(feats));
  set.positions.resize(static_cast<size_t>(n));
  int used = 0;
  for (size_t bi = 0; bi < ps.building_ids.size(); ++bi) {
    const fs::path dir = dirs[bi];
    const sim::Building b = sim::load_building(dir, false);
    std::vector<int> rows, vps;  // samples of this building, and their viewpoint indices
    for (int i = 0; i < n; ++i)
      if (ps.building[static_cast<size_t>(i)] == static_cast<int>(bi)) {
        const auto v = b.nav.find(ps.viewpoint[static_cast<size_t>(i)]);
        if (!v) throw sim::Error(dir.string(), "panorama set names viewpoint " + ps.viewpoint[static_cast<size_t>(i)] + ", not in the building");
        const auto& p = b.nav.viewpoints[static_cast<size_t>(*v)].position;
        set.positions[static_cast<size_t>(i)] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
        rows.push_back(i);
        vps.push_back(*v);
      }
    const auto pairs = engine::sample_pairs(b, vps, sampling, sim::hash64(std::to_string(seed) + "/pairs/" + b.id));
    for (const auto& p : pairs)
      set.pairs.push_back({rows[static_cast<size_t>(p.a)], rows[static_cast<size_t>(p.b)], p.same});
    used += !pairs.empty();
  }
  if (buildings_used) *buildings_used = used;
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
  const std::vector<fs::path> dirs = building_dirs(a.buildings);
  const auto pose = models::parse_pose_input(a.pose);
  if (!pose) throw sim::Error("--pose", "'" + a.pose + "' is not none | raw | fourier");
  const fs::path cnn_file = classifier_path(a.classifier);
  const models::RoomClassifier cnn = models::RoomClassifier::load(cnn_file);
  engine::PairSampling sampling;
  sampling.per_class = 300;
  sampling.far_share = 0.25;  // some far negatives, so pairs beyond 10 m are scored as different
  const models::PairSet data = extract(cnn, dirs, a.perception.cache, sampling, a.seed, "train localizer", nullptr);
  std::fprintf(stderr, "train localizer: %zu cameras, %zu balanced pairs from %zu buildings; features of %s\n",
               data.positions.size(), data.pairs.size(), dirs.size(), cnn_file.filename().string().c_str());
  std::vector<PoseInputRun> runs = {{*pose, fs::path(a.out)}};
  if (a.variants)
    for (models::PoseInput p : {models::PoseInput::kNone, models::PoseInput::kRaw, models::PoseInput::kFourier})
      if (p != *pose) runs.push_back({p, with_suffix(a.out, "." + models::pose_input_name(p) + fs::path(a.out).extension().string())});
  for (const PoseInputRun& run : runs) {
    models::SameRoomConfig c;
    c.feature_dim = cnn.feature_dim();
    c.pose = run.pose;
    models::SameRoomTraining opt;
    opt.seed = a.seed;
    std::vector<float> curve;
    const auto t0 = std::chrono::steady_clock::now();
    const models::SameRoomNet net = models::train_same_room(data, c, opt, &curve, [&](int epoch, float loss) {
      std::fprintf(stderr, "train localizer [%s pose]: epoch %d/%d  BCE %.4f\n", models::pose_input_name(run.pose).c_str(),
                   epoch + 1, opt.epochs, loss);
    });
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    net.save(run.out);
    const fs::path png = with_suffix(run.out, "_loss.png");
    write_png_atomically(loss_plot(curve, "same-room BCE per epoch (" + models::pose_input_name(run.pose) + " pose, seed " +
                                              std::to_string(a.seed) + ")"),
                         png);
    std::fprintf(stderr, "train localizer: train accuracy %.1f %%, %.1f s -> %s, %s\n", 100.0 * models::pair_accuracy(net, data),
                 secs, run.out.string().c_str(), png.string().c_str());
  }
  return 0;
}

int cmd_eval_localizer(const EvalLocalizerArgs& a) {
  const std::vector<fs::path> dirs = building_dirs(a.buildings);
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
  engine::PairSampling sampling;  // evaluation protocol: same floor, within 10 m, balanced
  sampling.per_class = 300;
  sampling.far_share = 0.0;
  int used = 0;
  const models::PairSet data = extract(cnn, dirs, a.cache, sampling, a.seed, "eval localizer", &used);
  nlohmann::json j;
  j["buildings"] = used;
  j["pairs"] = data.pairs.size();
  j["protocol"] = "balanced same-room / different-room pairs of labelled viewpoints on the same floor within 10 m";
  j["classifier"] = cnn_file.filename().string();
  nlohmann::json variants = nlohmann::json::array();
  for (size_t i = 0; i < nets.size(); ++i) {
    int right_same = 0, right_diff = 0, same = 0;
    const int F = nets[i].config().feature_dim;
    for (const auto& p : data.pairs) {
      const models::CameraInput ca{data.features.data.data() + static_cast<size_t>(p.a) * F, data.positions[static_cast<size_t>(p.a)]};
      const models::CameraInput cb{data.features.data.data() + static_cast<size_t>(p.b) * F, data.positions[static_cast<size_t>(p.b)]};
      const bool said_same = nets[i].score(ca, cb) > 0.5;
      if (p.same > 0.5f) ++same, right_same += said_same;
      else right_diff += !said_same;
    }
    const int diff = static_cast<int>(data.pairs.size()) - same;
    const double acc = data.pairs.empty() ? 0.0 : 100.0 * (right_same + right_diff) / static_cast<double>(data.pairs.size());
    nlohmann::json v;
    v["weights"] = weights[i].filename().string();
    v["pose"] = models::pose_input_name(nets[i].config().pose);
    v["accuracy"] = acc;
    v["same_room_recall"] = same ? 100.0 * right_same / same : 0.0;
    v["different_room_recall"] = diff ? 100.0 * right_diff / diff : 0.0;
    variants.push_back(v);
    std::printf("%-28s %-8s accuracy %.2f %%  (same %.1f %%, different %.1f %%)  on %zu pairs\n",
                weights[i].filename().string().c_str(), v["pose"].get<std::string>().c_str(), acc,
                v["same_room_recall"].get<double>(), v["different_room_recall"].get<double>(), data.pairs.size());
  }
  j["same_room_accuracy"] = variants.empty() ? 0.0 : variants[0]["accuracy"].get<double>();
  j["variants"] = variants;
  const fs::path out = a.out;
  const fs::path tmp = out.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp);
    f << j.dump(2) << "\n";
    if (!f) throw sim::Error(out.string(), "cannot write");
  }
  fs::rename(tmp, out);
  if (!a.append_md.empty()) {
    std::ostringstream md;
    md << "\n### Same-room classifier (" << used << " test buildings, " << data.pairs.size() << " pairs)\n\n"
       << "Balanced same-room / different-room pairs of viewpoints on the same floor within 10 m; features from "
       << cnn_file.filename().string() << ".\n\n"
       << "| variant | weights | accuracy % | same-room recall % | different-room recall % |\n|---|---|---|---|---|\n";
    char buf[256];
    for (const auto& v : variants) {
      std::snprintf(buf, sizeof buf, "| %s pose | %s | %.1f | %.1f | %.1f |\n", v["pose"].get<std::string>().c_str(),
                    v["weights"].get<std::string>().c_str(), v["accuracy"].get<double>(),
                    v["same_room_recall"].get<double>(), v["different_room_recall"].get<double>());
      md << buf;
    }
    md << "\nCommand: `" << a.command_line << "`\n";
    std::ofstream f(a.append_md, std::ios::app);
    f << md.str();
    if (!f) throw sim::Error(a.append_md, "cannot append");
  }
  return 0;
}

}  // namespace toponav::app
