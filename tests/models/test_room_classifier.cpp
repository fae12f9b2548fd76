// The room classifier: a tiny training run on a toy image set lowers the loss and beats chance;
// the same seed gives the same weights; weight files round-trip and a corrupt one is a one-line
// error naming the file; the two input paths (training sets, inference) give the same floats.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/room_classifier_data.h"
#include "engine/room_classifier_input.h"
#include "models/error.h"
#include "models/init.h"
#include "models/room_classifier_training.h"
#include "models/weights_io.h"

using namespace toponav;
using models::ImageSet;
using models::RoomClassifier;
using models::RoomClassifierConfig;
namespace fs = std::filesystem;

namespace {

/// 32×16 "panoramas" of 3 classes: a wall of random grey with one coloured blob (class 0 red,
/// 1 green, 2 blue) at a random column and height, plus noise — learnable at any heading.
ImageSet toy_set(int n, uint64_t seed) {
  models::Rng rng(seed);
  ImageSet s;
  s.width = 32, s.height = 16, s.box = 1;
  for (int i = 0; i < n; ++i) {
    const int c = i % 3, x0 = rng.index(32), y0 = rng.index(10);
    const int grey = 60 + rng.index(120);
    const size_t base = s.sums.size();
    s.sums.resize(base + s.image_values());
    for (int ch = 0; ch < 3; ++ch)
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x) {
          int v = grey + rng.index(40) - 20;
          const bool blob = y >= y0 && y < y0 + 6 && ((x - x0 + 32) % 32) < 6;
          if (blob) v = ch == c ? 230 : 40;
          s.sums[base + (static_cast<size_t>(ch) * 16 + y) * 32 + x] = static_cast<uint16_t>(std::clamp(v, 0, 255));
        }
    s.labels.push_back(c);
  }
  return s;
}

RoomClassifierConfig toy_config() {
  RoomClassifierConfig c;
  c.width = 32, c.height = 16;
  c.channels = {6, 12};
  c.classes = "abk";
  return c;
}

models::RoomTrainConfig toy_train() {
  models::RoomTrainConfig t;
  t.epochs = 6;
  t.batch = 16;
  t.lr = 5e-3f;
  t.seed = 3;
  return t;
}

fs::path out_dir() {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "room_classifier";
  fs::create_directories(p);
  return p;
}

}  // namespace

TEST(RoomClassifier, TinyTrainingLowersLossAndBeatsChance) {
  const ImageSet train = toy_set(240, 1), test = toy_set(90, 2);
  RoomClassifier m(toy_config(), 7);
  const double before = models::score_room_classifier(m, test).class_avg_top1();
  const models::RoomTrainLog log = models::train_room_classifier(m, train, toy_train());
  ASSERT_EQ(log.epoch_loss.size(), 6u);
  EXPECT_LT(log.epoch_loss.back(), 0.6f * log.epoch_loss.front());
  const models::RoomScores s = models::score_room_classifier(m, test);
  EXPECT_GT(s.class_avg_top1(), 70.0) << "chance is 33 %, untrained " << before;
  EXPECT_DOUBLE_EQ(s.class_avg_top5(), 100.0);  // 3 classes: top-5 holds all
}

TEST(RoomClassifier, SameSeedSameWeightsOtherSeedOthers) {
  const ImageSet train = toy_set(64, 1);
  auto run = [&](uint64_t seed) {
    RoomClassifier m(toy_config(), seed);
    models::RoomTrainConfig t = toy_train();
    t.epochs = 2, t.seed = seed;
    models::train_room_classifier(m, train, t);
    std::vector<float> all;
    for (const auto& [name, v] : m.params()) all.insert(all.end(), v->value.data.begin(), v->value.data.end());
    return all;
  };
  const auto a = run(11), b = run(11), c = run(12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(RoomClassifier, WeightFileRoundTripsConfigAndOutputs) {
  RoomClassifier m(toy_config(), 5);
  models::train_room_classifier(m, toy_set(48, 4), [] {
    auto t = toy_train();
    t.epochs = 1;
    return t;
  }());
  const fs::path f = out_dir() / "roundtrip.tnw";
  m.save(f);
  const RoomClassifier r = RoomClassifier::load(f);
  EXPECT_EQ(r.classes(), "abk");
  EXPECT_EQ(r.config().channels, (std::vector<int>{6, 12}));
  EXPECT_EQ(r.feature_dim(), 12);
  const ImageSet s = toy_set(5, 9);
  models::Tensor x({5, 3, 16, 32});
  for (int i = 0; i < 5; ++i) s.write(i, x, i);
  const auto o1 = m.forward(x), o2 = r.forward(x);
  EXPECT_EQ(o1.logits.data, o2.logits.data);
  EXPECT_EQ(o1.features.shape, (models::Shape{5, 12}));
  EXPECT_EQ(o1.features.data, o2.features.data);
}

TEST(RoomClassifier, RenderSizeIsStoredAndOldFilesReadAs512x256) {
  RoomClassifierConfig c = toy_config();
  c.render_width = 64, c.render_height = 32;
  const fs::path f = out_dir() / "render_size.tnw";
  RoomClassifier(c, 1).save(f);
  EXPECT_EQ(RoomClassifier::load(f).config().render_width, 64);
  EXPECT_EQ(RoomClassifier::load(f).config().render_height, 32);
  // a file written before config.render_size existed: the same tensors without it
  models::NamedParams old;
  for (const auto& [name, t] : models::read_weights(f))
    if (name != "config.render_size") old.emplace_back(name, models::constant(t));
  const fs::path g = out_dir() / "no_render_size.tnw";
  models::save_weights(g, old);
  const RoomClassifier r = RoomClassifier::load(g);
  EXPECT_EQ(r.config().render_width, 512);
  EXPECT_EQ(r.config().render_height, 256);
  // a render size that is no multiple of the input cannot be built
  c.render_width = 48;
  EXPECT_THROW(RoomClassifier(c, 1), models::Error);
}

TEST(RoomClassifier, CorruptWeightFileIsOneLineNamingTheFile) {
  RoomClassifier m(toy_config(), 5);
  const fs::path f = out_dir() / "corrupt.tnw";
  m.save(f);
  {
    std::fstream io(f, std::ios::in | std::ios::out | std::ios::binary);
    io.seekp(200);
    io.put('\x7f');
  }
  try {
    RoomClassifier::load(f);
    FAIL() << "a corrupt file loaded";
  } catch (const models::Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(f.string() + ": ", 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
  EXPECT_THROW(RoomClassifier::load(out_dir() / "missing.tnw"), models::Error);
}

TEST(RoomClassifier, TrainingSetAndInferenceInputsAgree) {
  // A synthetic 128×64 "render" box-filtered to 32×16 both ways, with a roll of 5 columns.
  sim::RenderOutput r;
  r.width = 128, r.height = 64;
  models::Rng rng(1);
  for (int i = 0; i < 128 * 64 * 3; ++i) r.rgb.push_back(static_cast<uint8_t>(rng.index(256)));
  ImageSet s;
  s.width = 32, s.height = 16;
  engine::append_panorama(r, 0, s);
  models::Tensor a({1, 3, 16, 32}), b({1, 3, 16, 32});
  s.write(0, a, 0, 5);
  engine::write_panorama_input(r, b, 0, 5);
  EXPECT_EQ(a.data, b.data);
  sim::RenderOutput odd = r;
  odd.width = 100;
  EXPECT_THROW(engine::write_panorama_input(odd, b, 0), models::Error);
}

TEST(RoomClassifier, PanoramaAppearanceIsTheMedianColourOfTheFloorAndWallBands) {
  // A 64×32 panorama: ceiling rows white, wall rows (12..19) green with a dark doorway 6 columns
  // wide, floor rows (26..31) slate with a red rug under 10 columns: the medians ignore both.
  sim::RenderOutput r;
  r.width = 64, r.height = 32;
  r.rgb.resize(64 * 32 * 3);
  auto put = [&](int x, int y, int R, int G, int B) {
    uint8_t* p = r.rgb.data() + r.index(x, y) * 3;
    p[0] = static_cast<uint8_t>(R), p[1] = static_cast<uint8_t>(G), p[2] = static_cast<uint8_t>(B);
  };
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      if (y < 12) put(x, y, 250, 250, 250);
      else if (y < 20) x < 6 ? put(x, y, 10, 10, 10) : put(x, y, 60, 160, 70);
      else if (y < 26) put(x, y, 128, 128, 128);
      else x >= 30 && x < 40 ? put(x, y, 200, 20, 20) : put(x, y, 70, 80, 90);
    }
  models::RoomClassifierConfig c;
  c.width = 32, c.height = 16;  // box-filtered 2×2 first, as the classifier reads it
  const std::vector<float> a = engine::panorama_appearance(engine::panorama_input(r, c), 0);
  ASSERT_EQ(a.size(), static_cast<size_t>(engine::kAppearanceDim));
  const float want[6] = {70, 80, 90, 60, 160, 70};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(a[static_cast<size_t>(k)], want[k] / 255.0f, 1e-4) << k;
  // The heading does not matter: a rolled input gives the same numbers.
  models::Tensor rolled({1, 3, 16, 32});
  engine::write_panorama_input(r, rolled, 0, 11);
  EXPECT_EQ(engine::panorama_appearance(rolled, 0), a);
  EXPECT_THROW(engine::panorama_appearance(rolled, 1), models::Error);
}

TEST(RoomClassifier, AnArchitectureLargerThanItsFileIsRefusedBeforeItIsBuilt) {
  // config tensors only, declaring two stages of 30,000 channels (8.1e9 kernel weights)
  const fs::path f = out_dir() / "huge.tnw";
  models::save_weights(f, {{"config.input_size", models::constant(models::Tensor::from({2}, {16.0f, 8.0f}))},
                           {"config.stem_stride", models::constant(models::Tensor::from({1}, {1.0f}))},
                           {"config.channels", models::constant(models::Tensor::from({2}, {30000.0f, 30000.0f}))},
                           {"config.classes", models::constant(models::Tensor::from({2}, {97.0f, 98.0f}))}});
  try {
    RoomClassifier::load(f);
    FAIL() << "a classifier of 30,000-channel stages was built from a small file";
  } catch (const models::Error& e) {
    EXPECT_NE(std::string(e.what()).find("huge.tnw: its architecture declares"), std::string::npos) << e.what();
  }
}
