// The view model: a tiny training run on a toy set where the label is only in the narrow part
// of the row, seeds, the weight file's round trip, and its errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "models/error.h"
#include "models/view_net.h"
#include "models/weights_io.h"

using namespace toponav::models;
namespace fs = std::filesystem;

namespace {

/// Rows of width 8: the first two numbers carry the class prototype (of 3 classes) plus noise,
/// the rest is noise of a larger scale.
ViewSet toy_views(uint64_t seed, int n) {
  Rng rng(seed);
  const float proto[3][2] = {{1.5f, 0.0f}, {-1.5f, 1.0f}, {0.0f, -1.5f}};
  ViewSet s;
  s.rows = Tensor({n, 8});
  for (int i = 0; i < n; ++i) {
    const int c = rng.index(3);
    s.labels.push_back(c);
    for (int k = 0; k < 8; ++k)
      s.rows.mat()(i, k) = (k < 2 ? proto[c][k] + static_cast<float>(0.3 * rng.normal()) : static_cast<float>(3.0 * rng.normal())) + 10.0f;
  }
  return s;
}

ViewNetConfig toy_config() {
  ViewNetConfig c;
  c.input_dim = 8;
  c.hidden = {16};
  c.classes = "kbl";
  return c;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(TOPONAV_TEST_OUTPUT) / "view_net" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(ViewNet, LearnsTheClassFromTheInformativeColumnsAndGeneralises) {
  const ViewSet train = toy_views(1, 600), test = toy_views(2, 300);
  ViewTraining opt;
  opt.epochs = 20;
  opt.batch = 32;
  Rng rng(0);
  const ViewNet fresh(toy_config(), rng);
  const ViewNet net = train_view_net(train, toy_config(), opt);
  EXPECT_LT(view_top1(fresh, test), 0.6);  // untrained: about a third
  EXPECT_GT(view_top1(net, test), 0.95);
  const Tensor p = net.probabilities(test.rows);
  ASSERT_EQ(p.dim(1), 3);
  for (int i = 0; i < p.dim(0); ++i) EXPECT_NEAR(p.mat()(i, 0) + p.mat()(i, 1) + p.mat()(i, 2), 1.0f, 1e-5f);
}

TEST(ViewNet, SameSeedSameWeightsAndTheFileRoundTrips) {
  const ViewSet train = toy_views(3, 200);
  ViewTraining opt;
  opt.epochs = 3;
  opt.seed = 5;
  const fs::path d = scratch("roundtrip");
  ViewNet a = train_view_net(train, toy_config(), opt);
  a.set_feature_source(0x12345678u);
  a.save(d / "a.tnw");
  train_view_net(train, toy_config(), opt).save(d / "b.tnw");
  opt.seed = 6;
  train_view_net(train, toy_config(), opt).save(d / "c.tnw");
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  EXPECT_NE(bytes(d / "b.tnw"), bytes(d / "c.tnw"));
  const ViewNet back = ViewNet::load(d / "a.tnw");
  EXPECT_EQ(back.classes(), "kbl");
  EXPECT_EQ(back.config().hidden, std::vector<int>{16});
  ASSERT_TRUE(back.feature_source().has_value());
  EXPECT_EQ(*back.feature_source(), 0x12345678u);
  EXPECT_EQ(back.probabilities(train.rows).data, a.probabilities(train.rows).data);
  // b (same seed, no source recorded) has the same weights as a
  EXPECT_EQ(ViewNet::load(d / "b.tnw").probabilities(train.rows).data, a.probabilities(train.rows).data);
}

TEST(ViewNet, BadInputAndBadFilesAreOneLineErrors) {
  const fs::path d = scratch("errors");
  Rng rng(0);
  const ViewNet net(toy_config(), rng);
  EXPECT_THROW(net.probabilities(Tensor({2, 7})), Error);  // wrong width
  Tensor nan({1, 8}, 0.0f);
  nan.data[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(net.probabilities(nan), Error);
  ViewSet empty;
  empty.rows = Tensor({0, 8});
  EXPECT_THROW(train_view_net(empty, toy_config(), {}), Error);
  ViewSet bad_label = toy_views(1, 10);
  bad_label.labels[0] = 3;
  EXPECT_THROW(train_view_net(bad_label, toy_config(), {}), Error);
  ViewNetConfig one_class = toy_config();
  one_class.classes = "k";
  EXPECT_THROW(ViewNet(one_class, rng), Error);
  // another model's file: no view meta
  save_weights(d / "other.tnw", {{"meta", constant(Tensor::from({2}, {7.0f, 1.0f}))}});
  try {
    ViewNet::load(d / "other.tnw");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "other.tnw").string()), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  // a NaN weight in an otherwise valid file
  ViewNet nan_net(toy_config(), rng);
  NamedParams np = nan_net.all_params();
  for (auto& [name, var] : np)
    if (name.find("weight") != std::string::npos) {
      var->value.data[0] = std::numeric_limits<float>::quiet_NaN();
      break;
    }
  try {  // never written: weights_io refuses non-finite values (and loading refuses them too: test_weights_io)
    save_weights(d / "nan.tnw", np);
    FAIL() << "wrote a NaN weight";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
  // an architecture far larger than the file: refused before the network is built
  // ([version 1, input 1e6, 2 classes, 2 hidden of 1e5, codes 'a' 'b']: 1e11 weights)
  save_weights(d / "huge.tnw", {{"meta", constant(Tensor::from({8}, {1.0f, 1e6f, 2.0f, 2.0f, 1e5f, 1e5f, 97.0f, 98.0f}))},
                                {"pad", constant(Tensor({1}))}});
  try {
    ViewNet::load(d / "huge.tnw");
    FAIL() << "a net of 1e11 weights was built from a small file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("huge.tnw: its architecture declares"), std::string::npos) << e.what();
  }
  std::ofstream(d / "text.tnw") << "not weights";
  EXPECT_THROW(ViewNet::load(d / "text.tnw"), Error);
  EXPECT_THROW(ViewNet::load(d / "missing.tnw"), Error);
}

TEST(ViewNet, TemperatureFitOnHeldOutViewsLowersTheirNllAndKeepsTheTopClass) {
  // an overconfident net: few rows, a fifth of the labels wrong, many epochs
  auto noisy = [](uint64_t seed, int n) {
    ViewSet s = toy_views(seed, n);
    Rng rng(seed + 100);
    for (int& l : s.labels)
      if (rng.uniform() < 0.2) l = (l + 1) % 3;
    return s;
  };
  const ViewSet train = noisy(5, 90), held = noisy(6, 400);
  ViewTraining opt;
  opt.epochs = 150;
  opt.batch = 16;
  ViewNet net = train_view_net(train, toy_config(), opt);
  const double top1 = view_top1(net, held), before = view_nll(net, held);
  const float t = fit_temperature(net, held);
  EXPECT_GT(t, 1.0f);  // softer than trained
  net.set_temperature(t);
  const double after = view_nll(net, held);
  EXPECT_LT(after, before);
  EXPECT_DOUBLE_EQ(view_top1(net, held), top1);
  for (float f : {0.8f, 1.25f}) {  // a minimum
    ViewNet other = net;
    other.set_temperature(t * f);
    EXPECT_GE(view_nll(other, held), after - 1e-6);
  }
  const fs::path d = scratch("temperature");
  net.save(d / "t.tnw");
  EXPECT_FLOAT_EQ(ViewNet::load(d / "t.tnw").temperature(), t);
  EXPECT_FLOAT_EQ(ViewNet(toy_config(), *std::make_unique<Rng>(1)).temperature(), 1.0f);
  EXPECT_THROW(net.set_temperature(0.0f), Error);
  EXPECT_THROW(net.set_temperature(std::numeric_limits<float>::quiet_NaN()), Error);
}
