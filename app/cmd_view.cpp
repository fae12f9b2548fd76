// toponav train view: the view model (models/view_net.h) on the shipped room classifier's
// feature maps of the train buildings' panoramas (the same renders, and with --cache the same
// cache, as `train perception`); and the view scores eval-perception reports.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "app/resources.h"
#include "app/view_scores.h"
#include "core/output_path.h"
#include "engine/learned_perception.h"
#include "engine/room_classifier_input.h"
#include "engine/view_features.h"
#include "models/parallel.h"
#include "models/weights_io.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "ui/image_output.h"
#include "ui/perception_plots.h"

namespace toponav::app {
namespace fs = std::filesystem;

engine::PanoramaSet panorama_set_for(const models::RoomClassifier& cnn, const std::vector<fs::path>& dirs,
                                     const std::string& cache, int threads, bool quiet, const char* what) {
  engine::PanoramaSetConfig pc = engine::panorama_set_config(cnn.config());
  pc.textures = furniture_textures();
  pc.render.threads = threads;
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](int done, int total) {
    if (!quiet)
      std::fprintf(stderr, "%s: panoramas of building %d/%d (%.0f s)\n", what, done, total,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  };
  return cache.empty() ? engine::render_panorama_set(dirs, pc, progress) : engine::cached_panorama_set(cache, dirs, pc, progress);
}

ViewScores score_views(const models::ViewNet& net, const engine::ViewSamples& s) {
  ViewScores v;
  v.candidates = s.set.size();
  if (v.candidates == 0) return v;
  const models::Tensor p = net.probabilities(s.set.rows);
  const int c = p.dim(1);
  int right = 0, other = 0, other_right = 0;
  for (int i = 0; i < s.set.size(); ++i) {
    const float* row = p.data.data() + static_cast<size_t>(i) * c;
    const bool ok = static_cast<int>(std::max_element(row, row + c) - row) == s.set.labels[static_cast<size_t>(i)];
    right += ok;
    if (s.other_room[static_cast<size_t>(i)]) ++other, other_right += ok;
  }
  v.top1 = 100.0 * right / v.candidates;
  v.other_room_candidates = other;
  v.top1_other_room = other ? 100.0 * other_right / other : 0.0;
  return v;
}

int cmd_train_view(const TrainArgs& a) {
  const fs::path png = fs::path(a.out).parent_path() / (fs::path(a.out).stem().string() + "_loss.png");
  toponav::check_output_file(png, toponav::OutputKind::kPng);
  const auto& tp = a.perception;
  models::set_num_threads(tp.threads);
  const fs::path cnn_file = a.classifier.empty() ? resources_dir() / "models" / engine::kRoomClassifierFile : fs::path(a.classifier);
  const models::RoomClassifier cnn = models::RoomClassifier::load(cnn_file);
  const std::vector<fs::path> dirs = sim::list_building_folders(a.buildings);
  if (!a.calibrate.empty() && a.view_temperature > 0)
    throw sim::Error("train view", "--temperature and --calibrate both set the softmax temperature: give one");
  if (!a.calibrate.empty()) sim::refuse_shared_buildings(dirs, "--buildings", sim::list_building_folders(a.calibrate), "--calibrate");
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const engine::PanoramaSet ps = panorama_set_for(cnn, dirs, tp.cache, tp.threads, tp.quiet, "train view");
  if (a.view_target != "own" && a.view_target != "cone") throw sim::Error("--target", "'" + a.view_target + "' is not own | cone");
  engine::ViewSampleOptions so;
  so.fine = a.view_fine;
  so.cone = a.view_target == "cone";
  const engine::ViewSamples data = engine::view_samples(cnn, ps, dirs, cnn.classes(), so);
  if (!tp.quiet)
    std::fprintf(stderr, "train view: %d views (%zu into another room) of %d panoramas, %d buildings (%.0f s)\n", data.set.size(),
                 static_cast<size_t>(std::count(data.other_room.begin(), data.other_room.end(), 1)), ps.images.front().size(),
                 data.buildings, seconds());
  models::ViewNetConfig c;
  c.input_dim = data.set.rows.dim(1);  // engine::view_row_dim of the layout asked for
  c.classes = cnn.classes();
  models::ViewTraining opt;
  opt.seed = a.seed;
  if (tp.epochs_given) opt.epochs = tp.epochs;
  std::vector<float> curve;
  models::ViewNet net = models::train_view_net(data.set, c, opt, &curve, [&](int epoch, float loss) {
    if (!tp.quiet) std::fprintf(stderr, "train view: epoch %d/%d  CE %.4f (%.0f s)\n", epoch + 1, opt.epochs, loss, seconds());
  });
  net.set_feature_source(models::weights_checksum(cnn_file));
  if (!a.calibrate.empty()) {  // temperature scaling on held-out views (the top class does not change)
    const std::vector<fs::path> held = sim::list_building_folders(a.calibrate);
    const engine::PanoramaSet hps = panorama_set_for(cnn, held, tp.cache, tp.threads, tp.quiet, "train view (calibration)");
    engine::ViewSampleOptions ho = so;
    ho.cone = false;  // the temperature is fit to the labels
    const engine::ViewSamples hv = engine::view_samples(cnn, hps, held, cnn.classes(), ho);
    const double before = models::view_nll(net, hv.set);
    net.set_temperature(models::fit_temperature(net, hv.set));
    std::fprintf(stderr, "train view: temperature %.3f fit on %d held-out views of %d buildings (NLL %.3f -> %.3f nats)\n",
                 net.temperature(), hv.set.size(), hv.buildings, before, models::view_nll(net, hv.set));
  }
  if (a.view_temperature > 0) net.set_temperature(static_cast<float>(a.view_temperature));
  net.save(a.out);
  ui::write_png_atomically(ui::draw_loss_curve({}, curve, std::string("view model") + (so.fine ? " (fine)" : "") + ": cross-entropy per epoch against " +
                                                              (so.cone ? "the view cone's types" : "the candidate's type") + " (seed " + std::to_string(a.seed) + ")"),
                           png);
  const ViewScores s = score_views(net, data);
  std::fprintf(stderr, "train view: train top-1 %.1f %% (into another room %.1f %%), %.0f s -> %s, %s\n", s.top1, s.top1_other_room,
               seconds(), a.out.c_str(), png.string().c_str());
  return 0;
}

}  // namespace toponav::app
