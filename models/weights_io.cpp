#include "models/weights_io.h"

#include <zlib.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/bytes.h"
#include "core/input_path.h"
#include "models/error.h"

namespace toponav::models {
namespace {

constexpr size_t kHeader = 8 + 4 + 8 + 4;  // magic, version, size, count

uint32_t crc_of(const char* data, size_t n) {
  return static_cast<uint32_t>(crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(data), static_cast<uInt>(n)));
}

std::string hex(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

std::string short_record(size_t at) { return "malformed: record at byte " + std::to_string(at) + " runs past the data"; }

}  // namespace

void save_weights(const std::filesystem::path& path, const NamedParams& params) {
  std::string body;
  std::set<std::string> names;
  for (const auto& [name, v] : params) {
    if (!names.insert(name).second) throw Error(path.string(), "duplicate tensor name '" + name + "'");
    // a diverged training (a NaN or huge learning rate) must not leave a file that loads
    for (float x : v->value.data)
      if (!std::isfinite(x))
        throw Error(path.string(), "not written: tensor '" + name + "' holds non-finite values (training diverged?)");
    put_string(body, name);
    put_bytes(body, static_cast<uint32_t>(v->value.rank()));
    for (int d : v->value.shape) put_bytes(body, static_cast<int32_t>(d));
    body.append(reinterpret_cast<const char*>(v->value.data.data()), v->value.size() * sizeof(float));
  }
  std::string out(kWeightMagic, 8);
  put_bytes(out, kWeightVersion);
  put_bytes(out, static_cast<uint64_t>(kHeader + body.size() + 4));
  put_bytes(out, static_cast<uint32_t>(params.size()));
  out += body;
  put_bytes(out, crc_of(out.data(), out.size()));

  toponav::write_file_atomically(path, out);
}

NamedTensors read_weights(const std::filesystem::path& path) {
  const std::string where = path.string();
  toponav::check_input_file(path, "weight file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(where, "cannot open weight file (" + toponav::open_failure(path) + ")");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (bytes.compare(0, std::min<size_t>(8, bytes.size()), kWeightMagic, std::min<size_t>(8, bytes.size())) != 0)
    throw Error(where, "wrong magic (not a toponav weight file: expected \"" + std::string(kWeightMagic) + "\")");
  if (bytes.size() < kHeader + 4)
    throw Error(where, "truncated: " + std::to_string(bytes.size()) + " bytes, shorter than the header");
  ByteReader r(bytes, 8, bytes.size(), where, short_record);
  const auto version = r.get<uint32_t>();
  if (version != kWeightVersion)
    throw Error(where, "format version " + std::to_string(version) + ", this build reads version " +
                           std::to_string(kWeightVersion));
  const auto size = r.get<uint64_t>();
  if (bytes.size() != size)
    throw Error(where, (bytes.size() < size ? "truncated: " : "trailing data: ") + std::to_string(bytes.size()) +
                           " bytes, the header says " + std::to_string(size));
  uint32_t stored;
  std::memcpy(&stored, bytes.data() + size - 4, 4);
  const uint32_t computed = crc_of(bytes.data(), size - 4);
  if (stored != computed)
    throw Error(where, "checksum differs: file says " + hex(stored) + ", contents give " + hex(computed));

  r.set_end(size - 4);
  NamedTensors out;
  std::set<std::string> seen;
  const auto count = r.get<uint32_t>();
  for (uint32_t i = 0; i < count; ++i) {
    std::string name = r.str();
    if (!seen.insert(name).second) throw Error(where, "malformed: tensor '" + name + "' appears twice");
    const auto rank = r.get<uint32_t>();
    if (rank > 8) throw Error(where, "malformed: tensor '" + name + "' declares rank " + std::to_string(rank));
    r.need(static_cast<size_t>(rank) * 4);
    Shape shape(rank);
    uint64_t numel = 1;
    for (auto& d : shape) {
      d = r.get<int32_t>();
      if (d < 0) throw Error(where, "malformed: tensor '" + name + "' has a negative dimension");
      numel *= static_cast<uint64_t>(d);
      if (numel > r.left() / sizeof(float) + 1)  // checked before anything is allocated
        throw Error(where, "malformed: tensor '" + name + "' declares more values than the file holds");
    }
    const char* values = r.take(static_cast<size_t>(numel) * sizeof(float));
    Tensor t(shape);
    if (t.size() > 0)  // an empty tensor has no buffer: memcpy of a null pointer is undefined
      std::memcpy(t.data.data(), values, t.size() * sizeof(float));
    for (float x : t.data)
      if (!std::isfinite(x)) throw Error(where, "tensor '" + name + "' holds non-finite values");
    out.emplace_back(std::move(name), std::move(t));
  }
  if (r.left() != 0) throw Error(where, "malformed: " + std::to_string(r.left()) + " bytes after the last tensor");
  return out;
}

uint32_t weights_checksum(const std::filesystem::path& path) {
  read_weights(path);  // every check first
  std::ifstream f(path, std::ios::binary);
  f.seekg(-4, std::ios::end);
  uint32_t stored = 0;
  f.read(reinterpret_cast<char*>(&stored), 4);
  if (!f) throw Error(path.string(), "cannot read its checksum");
  return stored;
}

std::string weights_label(const std::filesystem::path& path) {
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", weights_checksum(path));
  return path.filename().string() + " " + crc;
}

void load_weights(const std::filesystem::path& path, const NamedParams& params) {
  const std::string where = path.string();
  NamedTensors file = read_weights(path);
  std::map<std::string, Tensor*> by_name;
  for (auto& [name, t] : file) by_name[name] = &t;
  for (const auto& [name, v] : params) {
    const auto it = by_name.find(name);
    if (it == by_name.end()) throw Error(where, "missing tensor '" + name + "'");
    if (it->second->shape != v->value.shape)
      throw Error(where, "tensor '" + name + "' has shape " + shape_string(it->second->shape) +
                             " in the file, the model expects " + shape_string(v->value.shape));
  }
  if (file.size() != params.size()) {
    std::set<std::string> wanted;
    for (const auto& [name, v] : params) wanted.insert(name);
    for (const auto& [name, t] : file)
      if (!wanted.count(name)) throw Error(where, "unexpected tensor '" + name + "' (not in the model)");
  }
  for (const auto& [name, v] : params) v->value.data = by_name[name]->data;
}

double mlp_parameter_count(const std::vector<double>& widths) {
  double n = 0.0;
  for (size_t i = 1; i < widths.size(); ++i) n += widths[i - 1] * widths[i] + widths[i];
  return n;
}

void check_declared_values(const NamedTensors& file, double declared, const std::filesystem::path& path) {
  double held = 0.0;
  for (const auto& [name, t] : file) held += static_cast<double>(t.size());
  if (!(declared <= held)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "its architecture declares %.0f values, the file holds %.0f", declared, held);
    throw Error(path.string(), buf);
  }
}

Tensor checksum_tensor(uint32_t crc) {
  return Tensor::from({2}, {static_cast<float>(crc >> 16), static_cast<float>(crc & 0xffffu)});
}

uint32_t checksum_from_tensor(const Tensor& t, const std::filesystem::path& path) {
  const auto& v = t.data;
  if (v.size() != 2 || v[0] < 0 || v[0] > 65535 || v[1] < 0 || v[1] > 65535 || v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]))
    throw Error(path.string(), "tensor 'features_of' is not a checksum");
  return (static_cast<uint32_t>(v[0]) << 16) | static_cast<uint32_t>(v[1]);
}

void check_feature_source(std::optional<uint32_t> source, const std::filesystem::path& file,
                          const std::filesystem::path& classifier_file) {
  if (!source) return;
  const uint32_t have = weights_checksum(classifier_file);
  if (have == *source) return;
  char buf[160];
  std::snprintf(buf, sizeof buf, "trained on the features of another room classifier (checksum %08x; %s has %08x): retrain it",
                *source, classifier_file.filename().string().c_str(), have);
  throw Error(file.string(), buf);
}

}  // namespace toponav::models
