// toponav train perception: the room classifier (models/room_classifier.h) trained on lit
// panoramas of every included, labelled viewpoint of the train buildings (docs/perception.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/commands.h"
#include "app/resources.h"
#include "core/output_path.h"
#include "app/perception_report.h"
#include "app/size_option.h"
#include "sim/building_io.h"
#include "models/parallel.h"

namespace toponav::app {
namespace fs = std::filesystem;
namespace {

std::vector<int> parse_widths(const std::string& s) {
  std::vector<int> out;
  std::stringstream in(s);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      size_t used = 0;
      const int v = std::stoi(part, &used);
      if (used != part.size() || v < 1 || v > 1024) throw std::invalid_argument("range");
      out.push_back(v);
    } catch (const std::exception&) {
      throw sim::Error("--width", "expected channel widths like 16,32,64,128, got '" + s + "'");
    }
  }
  if (out.empty() || out.size() > 6) throw sim::Error("--width", "1 to 6 stages, got '" + s + "'");
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int cmd_train_perception(const TrainArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  const TrainPerceptionArgs& p = a.perception;
  models::RoomClassifierConfig mc;
  std::tie(mc.width, mc.height) = parse_size_option(p.size, "--size", 4096);
  if (mc.width < 4 || mc.height < 2) throw sim::Error("--size", "the room classifier needs at least 4x2, got '" + p.size + "'");
  std::tie(mc.render_width, mc.render_height) = parse_size_option(p.render_size, "--render-size", 4096);
  if (mc.render_width % mc.width || mc.render_height % mc.height)
    throw sim::Error("--render-size", p.render_size + " is not a multiple of --size " + p.size);
  mc.channels = parse_widths(p.width);
  mc.stem_stride = p.stem_stride;
  if (!p.classes.empty()) mc.classes = p.classes;
  for (char c : mc.classes) {
    if (!sim::region_code_index(c)) throw sim::Error("--classes", std::string("not a region code: '") + c + "'");
    if (std::count(mc.classes.begin(), mc.classes.end(), c) > 1)
      throw sim::Error("--classes", std::string("'") + c + "' is given twice");
  }
  if (mc.classes.size() < 2) throw sim::Error("--classes", "needs two codes or more");
  if (p.loss != "focal" && p.loss != "ce") throw sim::Error("--loss", "focal or ce, got '" + p.loss + "'");
  if (p.threads < 1) throw sim::Error("--threads", "at least 1");
  if (a.out.empty()) throw sim::Error("--out", "missing");
  const fs::path curve = p.curve.empty() ? fs::path(a.out).replace_extension(".loss.png") : fs::path(p.curve);
  toponav::refuse_same_output({{"--out", a.out}, {"--curve", curve}, {"--report", p.report}});
  toponav::check_output_file(curve, toponav::OutputKind::kPng);
  if (!p.report.empty()) toponav::check_output_file(p.report, toponav::OutputKind::kJson);
  if (!p.eval_buildings.empty()) sim::list_building_folders(p.eval_buildings);  // a bad folder fails now, not after training
  models::RoomTrainConfig tc;
  tc.epochs = p.epochs;
  tc.batch = p.batch;
  tc.lr = p.lr;
  tc.loss = p.loss == "focal" ? models::RoomLoss::kFocal : models::RoomLoss::kCrossEntropy;
  tc.gamma = p.gamma;
  tc.class_weight_power = p.class_weight_power;
  tc.seed = a.seed;
  models::RoomClassifier model(mc, a.seed);  // checks the config before any rendering
  models::set_num_threads(p.threads);

  engine::PanoramaSetConfig dc = engine::panorama_set_config(mc);
  dc.textures = furniture_textures();
  dc.render.threads = p.threads;
  const bool tty = !p.quiet && ::isatty(2);
  auto render_progress = [&](const char* what) {
    return [tty, what](int done, int total) {
      if (tty) std::fprintf(stderr, "\rtrain perception: rendering %s %d/%d buildings", what, done, total);
      if (tty && done == total) std::fprintf(stderr, "\n");
    };
  };
  const auto dirs = sim::list_building_folders(a.buildings);
  const auto t_render = std::chrono::steady_clock::now();
  const engine::PanoramaSet train = engine::cached_panorama_set(p.cache, dirs, dc, render_progress("train"));
  const double render_s = seconds_since(t_render);
  const models::ImageSet& data = train.images.front();
  if (!p.quiet)
    std::fprintf(stderr, "train perception: %d panoramas from %zu buildings (%.1f s), %d labelled viewpoints of other codes dropped\n",
                 data.size(), train.building_ids.size(), render_s, [&] {
                   int n = 0;
                   for (const auto& [c, k] : train.dropped) n += k;
                   return n;
                 }());

  const models::RoomTrainLog log = models::train_room_classifier(model, data, tc, [&](int epoch, const models::RoomTrainLog& l) {
    if (!p.quiet)
      std::fprintf(stderr, "train perception: epoch %d/%d loss %.4f train top-1 %.1f %% (%.0f s, %.0f images/s)\n", epoch,
                   tc.epochs, l.epoch_loss.back(), l.epoch_acc.back(), l.seconds, l.images_per_second);
  });
  model.save(a.out);
  char title[200];
  std::snprintf(title, sizeof title, "room classifier %s, %s, widths %s, seed %llu: training loss", p.size.c_str(),
                p.loss == "focal" ? "focal (gamma 0.5)" : "cross-entropy", p.width.c_str(),
                static_cast<unsigned long long>(a.seed));
  ui::write_png_atomically(ui::draw_loss_curve(log.batch_loss, log.epoch_loss, title), curve);
  const double total_s = seconds_since(t_start);
  std::fprintf(stderr, "train perception: -> %s (%zu params, F = %d, %d classes) and %s; total %.0f s (render %.0f s, train %.0f s)\n",
               a.out.c_str(), [&] {
                 size_t n = 0;
                 for (const auto& [name, v] : model.params()) n += v->value.size();
                 return n;
               }(), model.feature_dim(), model.num_classes(), curve.c_str(), total_s, render_s, log.seconds);

  nlohmann::json report = {{"size", p.size},
                           {"render_size", p.render_size},
                           {"width", p.width},
                           {"stem_stride", p.stem_stride},
                           {"params", [&] {
                              size_t n = 0;
                              for (const auto& [name, v] : model.params()) n += v->value.size();
                              return n;
                            }()},
                           {"loss", p.loss},
                           {"gamma", p.gamma},
                           {"epochs", p.epochs},
                           {"seed", a.seed},
                           {"classes", mc.classes},
                           {"train_panoramas", data.size()},
                           {"render_seconds", render_s},
                           {"train_seconds", log.seconds},
                           {"images_per_second", log.images_per_second},
                           {"final_loss", log.epoch_loss.back()}};
  if (!p.eval_buildings.empty()) {
    const auto t_eval = std::chrono::steady_clock::now();
    const engine::PanoramaSet test =
        engine::cached_panorama_set(p.cache, sim::list_building_folders(p.eval_buildings), dc, render_progress("eval"));
    const models::RoomScores s = models::score_room_classifier(model, test.images.front());
    std::fprintf(stderr, "train perception: on %s: class-averaged top-1 %.1f %%, top-5 %.1f %% (%d panoramas, %.0f s)\n",
                 p.eval_buildings.c_str(), s.class_avg_top1(), s.class_avg_top5(), test.images.front().size(),
                 seconds_since(t_eval));
    report["eval"] = scores_json(s, mc.classes);
    report["eval"]["buildings"] = test.building_ids.size();
  }
  report["total_seconds"] = seconds_since(t_start);
  if (!p.report.empty()) write_json_file_atomically(report, p.report);
  return 0;
}

}  // namespace toponav::app
