// The same-room classifier: pose encoding by hand, a tiny training run on a toy pair set, seeds,
// and weight-file errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "models/error.h"
#include "models/room_classifier.h"
#include "models/same_room.h"
#include "models/weights_io.h"

using namespace toponav::models;

namespace {

/// Toy world: 12 rooms in a row along x (6 m wide), each with a feature prototype; rooms 2k and
/// 2k+1 share a prototype, so features alone cannot tell those neighbours apart but the pose can.
/// Cameras: 8 per room, feature = prototype + noise.
PairSet toy_pairs(uint64_t seed, int pairs) {
  Rng rng(seed);
  constexpr int kRooms = 12, kPerRoom = 8, kDim = 6;
  std::vector<std::vector<float>> proto(kRooms / 2, std::vector<float>(kDim));
  Rng proto_rng(99);  // the same prototypes for train and test sets
  for (auto& p : proto)
    for (float& v : p) v = static_cast<float>(proto_rng.normal());
  PairSet s;
  s.features = Tensor({kRooms * kPerRoom, kDim});
  std::vector<int> room;
  for (int r = 0; r < kRooms; ++r)
    for (int c = 0; c < kPerRoom; ++c) {
      const int i = static_cast<int>(room.size());
      room.push_back(r);
      for (int k = 0; k < kDim; ++k)
        s.features.mat()(i, k) = proto[static_cast<size_t>(r / 2)][static_cast<size_t>(k)] + static_cast<float>(0.4 * rng.normal());
      s.positions.push_back({static_cast<float>(6.0 * r + 0.5 + 5.0 * rng.uniform()), static_cast<float>(4.0 * rng.uniform()), 1.5f});
    }
  const int n = static_cast<int>(room.size());
  while (static_cast<int>(s.pairs.size()) < pairs) {
    const bool want_same = s.pairs.size() % 2 == 0;
    const int a = rng.index(n);
    int b = rng.index(n);
    if (a == b || (room[static_cast<size_t>(a)] == room[static_cast<size_t>(b)]) != want_same) continue;
    if (!want_same && std::abs(room[static_cast<size_t>(a)] - room[static_cast<size_t>(b)]) > 2) continue;  // near negatives
    s.pairs.push_back({a, b, want_same ? 1.0f : 0.0f});
  }
  return s;
}

std::vector<float> flat_weights(const SameRoomNet& net) {
  std::vector<float> w;
  for (const auto& [name, v] : net.all_params()) w.insert(w.end(), v->value.data.begin(), v->value.data.end());
  return w;
}

SameRoomConfig small_config(PoseInput pose) {
  SameRoomConfig c;
  c.feature_dim = 6;
  c.pose = pose;
  c.hidden = {32, 16, 8};
  return c;
}

}  // namespace

TEST(SameRoom, FourierEncodingByHand) {
  const std::vector<float> e = fourier_encode({0.25f, 1.0f}, 2);
  ASSERT_EQ(e.size(), 10u);
  const float r = static_cast<float>(std::sqrt(0.5));
  const std::vector<float> want = {0.25f, r, r, 1.0f, 0.0f,  // 0.25: sin/cos(π/4), sin/cos(π/2)
                                   1.0f, 0.0f, -1.0f, 0.0f, 1.0f};  // 1: sin/cos(π), sin/cos(2π)
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(e[i], want[i], 1e-6) << i;
  EXPECT_EQ(fourier_encode({0.5f}).size(), 11u);  // L = 5: 1 + 2·5
  EXPECT_EQ(pose_dim(PoseInput::kFourier), 44);
  EXPECT_EQ(pose_dim(PoseInput::kRaw), 4);
  EXPECT_EQ(pose_dim(PoseInput::kNone), 0);
}

TEST(SameRoom, RelativePoseIsSymmetricScaledAndClamped) {
  const auto u = relative_pose({1.0f, 2.0f, 1.5f}, {4.0f, -2.0f, 1.5f});
  EXPECT_NEAR(u[0], 0.3f, 1e-6);   // |Δx| = 3 m
  EXPECT_NEAR(u[1], 0.4f, 1e-6);   // |Δy| = 4 m
  EXPECT_NEAR(u[2], 0.0f, 1e-6);
  EXPECT_NEAR(u[3], 0.5f, 1e-6);   // 5 m
  EXPECT_EQ(u, relative_pose({4.0f, -2.0f, 1.5f}, {1.0f, 2.0f, 1.5f}));
  const auto far = relative_pose({0, 0, 0}, {100.0f, 0, 0});
  EXPECT_FLOAT_EQ(far[0], kPoseClamp);
}

TEST(SameRoom, TinyTrainingLowersLossAndBeatsChance) {
  const PairSet train = toy_pairs(1, 2000), test = toy_pairs(2, 600);
  SameRoomTraining opt;
  opt.epochs = 15;
  opt.batch = 50;
  opt.lr = 3e-3f;
  std::vector<float> curve;
  const SameRoomNet net = train_same_room(train, small_config(PoseInput::kFourier), opt, &curve);
  ASSERT_EQ(curve.size(), 15u);
  EXPECT_LT(curve.back(), 0.6f * curve.front());
  const double acc = pair_accuracy(net, test);
  EXPECT_GT(acc, 0.80) << "held-out toy accuracy";
  // Without pose the shared prototypes cap what features can tell apart.
  const SameRoomNet blind = train_same_room(train, small_config(PoseInput::kNone), opt);
  EXPECT_GT(acc, pair_accuracy(blind, test) + 0.05);
}

TEST(SameRoom, ScoreIsSymmetric) {
  const PairSet s = toy_pairs(3, 10);
  Rng rng(5);
  const SameRoomNet net(small_config(PoseInput::kFourier), rng);
  const CameraInput a{s.features.data.data(), s.positions[0]}, b{s.features.data.data() + 6 * 9, s.positions[9]};
  EXPECT_DOUBLE_EQ(net.score(a, b), net.score(b, a));
}

TEST(SameRoom, SameSeedSameWeights) {
  const PairSet train = toy_pairs(1, 400);
  SameRoomTraining opt;
  opt.epochs = 3;
  const auto w1 = flat_weights(train_same_room(train, small_config(PoseInput::kFourier), opt));
  const auto w2 = flat_weights(train_same_room(train, small_config(PoseInput::kFourier), opt));
  opt.seed = 1;
  const auto w3 = flat_weights(train_same_room(train, small_config(PoseInput::kFourier), opt));
  EXPECT_EQ(w1, w2);
  EXPECT_NE(w1, w3);
}

TEST(SameRoom, WeightFileRoundTripAndCorruptFile) {
  const auto dir = std::filesystem::temp_directory_path() / "toponav_same_room_test";
  std::filesystem::create_directories(dir);
  const PairSet s = toy_pairs(3, 200);
  SameRoomTraining opt;
  opt.epochs = 1;
  const SameRoomNet net = train_same_room(s, small_config(PoseInput::kRaw), opt);
  const auto path = dir / "sr.tpw";
  net.save(path);
  const SameRoomNet back = SameRoomNet::load(path);
  EXPECT_EQ(back.config().pose, PoseInput::kRaw);
  EXPECT_EQ(flat_weights(back), flat_weights(net));
  {  // flip a byte in the middle: the checksum catches it
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(std::filesystem::file_size(path) / 2));
    f.put('\x7f');
  }
  try {
    SameRoomNet::load(path);
    FAIL() << "corrupt file loaded";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  std::filesystem::remove_all(dir);
}

TEST(SameRoom, RecordsTheRoomClassifierItsFeaturesCameFrom) {
  const auto dir = std::filesystem::temp_directory_path() / "toponav_same_room_source_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // Two room classifiers of the same architecture (same feature width), different weights.
  RoomClassifierConfig rc;
  rc.width = 16;
  rc.height = 8;
  rc.channels = {4, 8};
  RoomClassifier(rc, 1).save(dir / "a.tnw");
  RoomClassifier(rc, 2).save(dir / "b.tnw");
  SameRoomTraining opt;
  opt.epochs = 1;
  SameRoomNet net = train_same_room(toy_pairs(3, 100), small_config(PoseInput::kFourier), opt);
  const auto legacy = dir / "legacy.tnw";
  net.save(legacy);  // no source recorded: accepted with any classifier
  EXPECT_FALSE(SameRoomNet::load(legacy).feature_source());
  EXPECT_NO_THROW(check_feature_source(SameRoomNet::load(legacy), legacy, dir / "b.tnw"));

  net.set_feature_source(weights_checksum(dir / "a.tnw"));
  const auto path = dir / "sr.tnw";
  net.save(path);
  const SameRoomNet back = SameRoomNet::load(path);
  ASSERT_TRUE(back.feature_source());
  EXPECT_EQ(*back.feature_source(), weights_checksum(dir / "a.tnw"));
  EXPECT_EQ(flat_weights(back), flat_weights(net));
  EXPECT_NO_THROW(check_feature_source(back, path, dir / "a.tnw"));
  try {
    check_feature_source(back, path, dir / "b.tnw");
    FAIL() << "features of another classifier accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("another room classifier"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  std::filesystem::remove_all(dir);
}

namespace {

/// Toy pairs whose features and poses carry nothing: every camera has the same feature
/// distribution and position spread; same-room pairs share a room colour, different-room pairs
/// are of two rooms whose colours differ by at least 0.1 in one channel.
PairSet colour_pairs(uint64_t seed, int pairs) {
  Rng rng(seed);
  constexpr int kRooms = 16, kPerRoom = 6, kDim = 6, kColours = 6;
  std::vector<std::vector<float>> colour(kRooms, std::vector<float>(kColours));
  for (int r = 0; r < kRooms; ++r)
    for (int k = 0; k < kColours; ++k) colour[static_cast<size_t>(r)][static_cast<size_t>(k)] = 0.3f + 0.02f * static_cast<float>(r % 4);
  for (int r = 0; r < kRooms; ++r) colour[static_cast<size_t>(r)][static_cast<size_t>(r % kColours)] += 0.1f + 0.02f * static_cast<float>(r / kColours);
  PairSet s;
  s.features = Tensor({kRooms * kPerRoom, kDim});
  s.appearance = Tensor({kRooms * kPerRoom, kColours});
  std::vector<int> room;
  for (int r = 0; r < kRooms; ++r)
    for (int c = 0; c < kPerRoom; ++c) {
      const int i = static_cast<int>(room.size());
      room.push_back(r);
      for (int k = 0; k < kDim; ++k) s.features.mat()(i, k) = static_cast<float>(rng.normal());
      for (int k = 0; k < kColours; ++k)
        s.appearance.mat()(i, k) = colour[static_cast<size_t>(r)][static_cast<size_t>(k)] + static_cast<float>(0.005 * rng.normal());
      s.positions.push_back({static_cast<float>(3.0 * rng.uniform()), static_cast<float>(3.0 * rng.uniform()), 1.5f});
    }
  const int n = static_cast<int>(room.size());
  while (static_cast<int>(s.pairs.size()) < pairs) {
    const bool want_same = s.pairs.size() % 2 == 0;
    const int a = rng.index(n), b = rng.index(n);
    if (a == b || (room[static_cast<size_t>(a)] == room[static_cast<size_t>(b)]) != want_same) continue;
    s.pairs.push_back({a, b, want_same ? 1.0f : 0.0f});
  }
  return s;
}

}  // namespace

TEST(SameRoom, ANetThatComparesColoursTellsRoomsApartThatFeaturesAndPoseCannot) {
  const PairSet train = colour_pairs(1, 3000), test = colour_pairs(2, 600);
  SameRoomTraining opt;
  opt.epochs = 15;
  opt.batch = 50;
  opt.lr = 3e-3f;
  SameRoomConfig c = small_config(PoseInput::kFourier);
  c.appearance_dim = 6;
  const SameRoomNet net = train_same_room(train, c, opt);
  EXPECT_EQ(net.input_dim(), 2 * 6 + 44 + 6);
  const double with = pair_accuracy(net, test);
  const double without = pair_accuracy(train_same_room(train, small_config(PoseInput::kFourier), opt), test);
  EXPECT_GT(with, 0.9);
  EXPECT_LT(without, 0.65);
  // The colour input is 10·|a − b| per number: symmetric, and zero for the same colours.
  std::vector<float> row(static_cast<size_t>(net.input_dim()));
  const CameraInput a = test.camera(0), b = test.camera(7);
  net.input_row(a, b, row.data());
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(row[static_cast<size_t>(56 + k)], kAppearanceScale * std::fabs(a.appearance[k] - b.appearance[k]));
  EXPECT_DOUBLE_EQ(net.score(a, b), net.score(b, a));
  // A camera without colours is an error for such a net, not a silent zero.
  const CameraInput bare{a.feature, a.position, nullptr};
  EXPECT_THROW(net.score(bare, b), Error);
  // A set without colours cannot train it.
  PairSet no_colours = train;
  no_colours.appearance = Tensor();
  EXPECT_THROW(train_same_room(no_colours, c, opt), Error);
}

TEST(SameRoom, AVersionOneFileLoadsAsANetWithoutAppearance) {
  const auto dir = std::filesystem::temp_directory_path() / "toponav_same_room_v1_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  SameRoomTraining opt;
  opt.epochs = 1;
  const PairSet s = toy_pairs(3, 100);
  const SameRoomNet net = train_same_room(s, small_config(PoseInput::kRaw), opt);
  // The layout before colours: [1, feature_dim, pose, L, hidden count, hidden...].
  NamedParams p = net.all_params();
  ASSERT_EQ(p.front().first, "meta");
  p.front().second = constant(Tensor::from({8}, {1, 6, 1, 5, 3, 32, 16, 8}));
  save_weights(dir / "v1.tnw", p);
  const SameRoomNet back = SameRoomNet::load(dir / "v1.tnw");
  EXPECT_EQ(back.config().appearance_dim, 0);
  EXPECT_EQ(back.config().pose, PoseInput::kRaw);
  EXPECT_EQ(back.config().hidden, (std::vector<int>{32, 16, 8}));
  EXPECT_DOUBLE_EQ(back.score(s.camera(0), s.camera(5)), net.score(s.camera(0), s.camera(5)));
  // Numbers that are not small whole ones are refused before any cast (1e30 as a width, 16.5, 2.5).
  for (const std::vector<float>& bad : {std::vector<float>{1, 1e30f, 1, 5, 3, 32, 16, 8}, std::vector<float>{1, 6, 1, 5, 3, 32, 16.5f, 8},
                                        std::vector<float>{2, 6, 1, 5, 2.5f, 3, 32, 16, 8}, std::vector<float>{2, 6, 1, 5, 0, 1e30f, 32}}) {
    p.front().second = constant(Tensor::from({static_cast<int>(bad.size())}, bad));
    save_weights(dir / "bad.tnw", p);
    try {
      SameRoomNet::load(dir / "bad.tnw");
      FAIL() << "a meta of " << bad[1] << " loaded";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.tnw"), std::string::npos) << e.what();
    }
  }
  // An architecture far larger than the file (widths of 60,000: 3.6e9 weights from a small
  // file) is refused before any network is built, not allocated.
  p.front().second = constant(Tensor::from({9}, {2, 6, 1, 5, 0, 3, 60000, 60000, 8}));
  save_weights(dir / "huge.tnw", p);
  try {
    SameRoomNet::load(dir / "huge.tnw");
    FAIL() << "a net of 60,000-wide layers was built from a small file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("huge.tnw: its architecture declares"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}
