// The weight file: a round trip restores every value; each kind of damage or mismatch gives
// exactly one line naming the file and what differs; writes leave no temporary file behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cstring>
#include <iterator>
#include <limits>

#include "models/error.h"
#include "models/layers.h"
#include "models/weights_io.h"

using namespace toponav::models;
namespace fs = std::filesystem;

namespace {

fs::path out_dir() {
  const fs::path d = fs::path(TOPONAV_TEST_OUTPUT) / "models_weights";
  fs::create_directories(d);
  return d;
}

NamedParams model(uint64_t seed, int hidden = 4) {
  Rng rng(seed);
  const MLP mlp({3, hidden, 2}, rng);
  return mlp.params();
}

std::string bytes_of(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& b) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(b.data(), static_cast<std::streamsize>(b.size()));
}

/// The message load_weights throws for `file` into a fresh model, or "" if it loads.
std::string load_error(const fs::path& file, const NamedParams& into) {
  try {
    load_weights(file, into);
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
    return e.what();
  }
  return "";
}

/// A saved model of seed 1 at `name`, returned with its bytes.
std::string saved(const fs::path& path) {
  save_weights(path, model(1));
  return bytes_of(path);
}

}  // namespace

TEST(ModelsWeightsIo, RoundTripRestoresEveryValue) {
  const fs::path p = out_dir() / "round_trip.tpw";
  const NamedParams a = model(1), b = model(2);
  save_weights(p, a);
  ASSERT_NE(a[0].second->value.data, b[0].second->value.data);
  load_weights(p, b);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first);
    EXPECT_EQ(a[i].second->value.data, b[i].second->value.data) << a[i].first;
  }
  const auto file = read_weights(p);
  ASSERT_EQ(file.size(), 4u);
  EXPECT_EQ(file[0].first, "fc0.weight");
  EXPECT_EQ(file[0].second.shape, (Shape{3, 4}));
}

TEST(ModelsWeightsIo, AtomicWriteLeavesOnlyTheFile) {
  const fs::path d = out_dir() / "atomic";
  fs::remove_all(d);
  fs::create_directories(d);
  save_weights(d / "w.tpw", model(1));
  save_weights(d / "w.tpw", model(2));  // overwrite in place
  int files = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "w.tpw");
  }
  EXPECT_EQ(files, 1);
  const NamedParams m = model(3);
  load_weights(d / "w.tpw", m);
  EXPECT_EQ(m[0].second->value.data, model(2)[0].second->value.data);
}

TEST(ModelsWeightsIo, CorruptFilesNameWhatDiffers) {
  const fs::path p = out_dir() / "corrupt.tpw";
  const std::string good = saved(p);
  const std::string where = p.string() + ": ";

  std::string b = good;
  b[0] = 'X';
  write_bytes(p, b);
  EXPECT_EQ(load_error(p, model(2)), where + "wrong magic (not a toponav weight file: expected \"TOPONAVW\")");

  b = good;
  b[8] = 7;  // version field, little-endian u32 at byte 8
  write_bytes(p, b);
  EXPECT_EQ(load_error(p, model(2)), where + "format version 7, this build reads version 1");

  write_bytes(p, good.substr(0, good.size() - 10));
  EXPECT_EQ(load_error(p, model(2)), where + "truncated: " + std::to_string(good.size() - 10) +
                                         " bytes, the header says " + std::to_string(good.size()));

  write_bytes(p, good.substr(0, 12));
  EXPECT_EQ(load_error(p, model(2)), where + "truncated: 12 bytes, shorter than the header");
  write_bytes(p, good.substr(0, 5));
  EXPECT_EQ(load_error(p, model(2)), where + "truncated: 5 bytes, shorter than the header");
  write_bytes(p, "");
  EXPECT_EQ(load_error(p, model(2)), where + "truncated: 0 bytes, shorter than the header");

  b = good;
  b[b.size() - 20] ^= 0x40;  // a value byte
  write_bytes(p, b);
  const std::string msg = load_error(p, model(2));
  EXPECT_EQ(msg.rfind(where + "checksum differs: file says 0x", 0), 0u) << msg;
  EXPECT_NE(msg.find(", contents give 0x"), std::string::npos) << msg;

  write_bytes(p, good);
  EXPECT_EQ(load_error(p, model(2)), "");
  EXPECT_EQ(load_error(fs::path(out_dir() / "absent.tpw"), model(2)),
            (out_dir() / "absent.tpw").string() + ": cannot open weight file (No such file or directory)");
}

TEST(ModelsWeightsIo, MismatchedModelsNameTheTensor) {
  const fs::path p = out_dir() / "mismatch.tpw";
  saved(p);
  const std::string where = p.string() + ": ";

  EXPECT_EQ(load_error(p, model(2, 5)),
            where + "tensor 'fc0.weight' has shape [3, 4] in the file, the model expects [3, 5]");

  NamedParams more = model(2);
  more.emplace_back("extra.bias", parameter(Tensor({2})));
  EXPECT_EQ(load_error(p, more), where + "missing tensor 'extra.bias'");

  NamedParams fewer = model(2);
  fewer.pop_back();
  EXPECT_EQ(load_error(p, fewer), where + "unexpected tensor 'fc1.bias' (not in the model)");

  NamedParams renamed = model(2);
  renamed[1].first = "fc0.b";
  EXPECT_EQ(load_error(p, renamed), where + "missing tensor 'fc0.b'");
}

namespace {

/// CRC-32 (IEEE), as the file's last four bytes hold it over everything before them.
uint32_t crc32_of(const std::string& b, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= static_cast<uint8_t>(b[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void reseal(std::string& b) {
  const uint32_t c = crc32_of(b, b.size() - 4);
  std::memcpy(b.data() + b.size() - 4, &c, 4);
}

}  // namespace

TEST(ModelsWeightsIo, NonFiniteWeightsAreNeitherWrittenNorLoaded) {
  const fs::path p = out_dir() / "nan.tpw";
  const std::string good = saved(p);
  {  // the test's CRC is the file's
    std::string b = good;
    reseal(b);
    ASSERT_EQ(b, good);
  }
  // a NaN in a tensor: refused when saving, and nothing is written
  NamedParams m = model(1);
  m.front().second->value.data[0] = std::numeric_limits<float>::quiet_NaN();
  const fs::path never = out_dir() / "never.tpw";
  fs::remove(never);
  try {
    save_weights(never, m);
    ADD_FAILURE() << "saved NaN weights";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds non-finite values"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(never));
  // a file whose last value is NaN (with a valid checksum, as a buggy writer would leave it): refused
  std::string b = good;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(b.data() + b.size() - 8, &nan, 4);
  reseal(b);
  write_bytes(p, b);
  EXPECT_NE(load_error(p, model(2)).find("holds non-finite values"), std::string::npos);
}

TEST(ModelsWeightsIo, AShapeLargerThanTheFileIsRefusedBeforeAnythingIsAllocated) {
  const fs::path p = out_dir() / "huge.tpw";
  std::string b = saved(p);
  // the first tensor: header (24 bytes), name length, name, rank, dims
  uint32_t len = 0, rank = 0;
  std::memcpy(&len, b.data() + 24, 4);
  std::memcpy(&rank, b.data() + 28 + len, 4);
  ASSERT_EQ(rank, 2u);
  const int32_t dims[2] = {65536, 16384};  // 4.3 GB of floats declared in a file of a few hundred bytes
  std::memcpy(b.data() + 32 + len, dims, 8);
  reseal(b);
  write_bytes(p, b);
  EXPECT_NE(load_error(p, model(2)).find("declares more values than the file holds"), std::string::npos) << load_error(p, model(2));
  rank = 1u << 30;  // an absurd rank
  b = saved(p);
  std::memcpy(b.data() + 28 + len, &rank, 4);
  reseal(b);
  write_bytes(p, b);
  EXPECT_NE(load_error(p, model(2)).find("declares rank"), std::string::npos);
  EXPECT_NE(load_error(out_dir(), model(2)).find("is a folder"), std::string::npos);
}

TEST(ModelsWeightsIo, AnEmptyTensorReadsAsEmpty) {
  // found by fuzz_weights: a dimension of 0 made read_weights memcpy into a null buffer (UBSan)
  std::string b = "TOPONAVW";
  const auto put = [&](const auto& v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(uint32_t{1});
  put(uint64_t{0});  // the total size, set below
  put(uint32_t{1});  // one tensor
  put(uint32_t{1});
  b += "e";
  put(uint32_t{2});  // rank 2: [0, 3]
  put(int32_t{0});
  put(int32_t{3});
  put(uint32_t{0});  // the CRC, set below
  const uint64_t n = b.size();
  std::memcpy(b.data() + 12, &n, 8);
  reseal(b);
  const fs::path p = out_dir() / "empty_tensor.tpw";
  write_bytes(p, b);
  const NamedTensors t = read_weights(p);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].first, "e");
  EXPECT_EQ(t[0].second.size(), 0u);
}

// A second copy of a tensor appended (count, size and checksum made right): the last copy used to
// win silently (a zeroed duplicate embedding changed an eval's SPL). Refused, naming the tensor.
TEST(ModelsWeightsIo, ADuplicatedTensorIsRefused) {
  const fs::path p = out_dir() / "dup.tpw";
  std::string b = saved(p);
  uint32_t len = 0, rank = 0, count = 0;
  std::memcpy(&count, b.data() + 20, 4);
  std::memcpy(&len, b.data() + 24, 4);
  std::memcpy(&rank, b.data() + 28 + len, 4);
  uint64_t numel = 1;
  for (uint32_t k = 0; k < rank; ++k) {
    int32_t d = 0;
    std::memcpy(&d, b.data() + 32 + len + 4 * k, 4);
    numel *= static_cast<uint64_t>(d);
  }
  const std::string first = b.substr(24, 8 + len + 4 * rank + 4 * numel);
  const std::string name = b.substr(28, len);
  b.insert(b.size() - 4, first);
  ++count;
  std::memcpy(b.data() + 20, &count, 4);
  const uint64_t size = b.size();
  std::memcpy(b.data() + 12, &size, 8);
  reseal(b);
  write_bytes(p, b);
  const std::string m = load_error(p, model(1));
  EXPECT_NE(m.find("tensor '" + name + "' appears twice"), std::string::npos) << m;
}
