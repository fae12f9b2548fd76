#include "sim/furniture/model.h"

#include <cstring>

#include "sim/error.h"

namespace toponav::sim {
namespace {

constexpr char kMagic[4] = {'T', 'N', 'F', 'M'};
constexpr uint32_t kVersion = 1;

template <typename T>
void put(std::string& out, const T& x) {
  out.append(reinterpret_cast<const char*>(&x), sizeof(T));
}

void put_string(std::string& out, const std::string& s) {
  put(out, static_cast<uint32_t>(s.size()));
  out += s;
}

/// Bounds-checked reader over the file's bytes.
struct Reader {
  const std::string& bytes;
  const std::string& where;
  size_t pos = 0;

  template <typename T>
  T get() {
    need(sizeof(T));
    T x;
    std::memcpy(&x, bytes.data() + pos, sizeof(T));
    pos += sizeof(T);
    return x;
  }
  std::string get_string() {
    const uint32_t n = get<uint32_t>();
    need(n);
    std::string s = bytes.substr(pos, n);
    pos += n;
    return s;
  }
  uint32_t get_count(size_t item_bytes) {
    const uint32_t n = get<uint32_t>();
    need(static_cast<size_t>(n) * item_bytes);  // a corrupt count cannot ask for a huge allocation
    return n;
  }
  void need(size_t n) const {
    if (bytes.size() - pos < n) throw Error(where, "truncated furniture model");
  }
};

}  // namespace

std::string encode_furniture_model(const FurnitureModel& m) {
  std::string out(kMagic, 4);
  put(out, kVersion);
  for (double x : {m.width, m.depth, m.height, m.elevation}) put(out, x);
  put(out, static_cast<uint32_t>(m.materials.size()));
  for (const Material& mat : m.materials) {
    put_string(out, mat.name);
    for (int c = 0; c < 3; ++c) put(out, mat.albedo[c]);
    put_string(out, mat.texture);
  }
  put(out, static_cast<uint32_t>(m.vertices.size()));
  for (const auto& v : m.vertices)
    for (int c = 0; c < 3; ++c) put(out, v[c]);
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector2f uv = i < m.uvs.size() ? m.uvs[i] : Eigen::Vector2f::Zero();
    put(out, uv.x());
    put(out, uv.y());
  }
  put(out, static_cast<uint32_t>(m.triangles.size()));
  for (const auto& t : m.triangles)
    for (uint32_t k : t) put(out, k);
  for (int mat : m.tri_material) put(out, static_cast<uint32_t>(mat));
  return out;
}

FurnitureModel decode_furniture_model(const std::string& bytes, const std::string& where) {
  Reader r{bytes, where};
  r.need(4);
  if (std::memcmp(bytes.data(), kMagic, 4) != 0) throw Error(where, "not a furniture model (bad magic)");
  r.pos = 4;
  if (const uint32_t v = r.get<uint32_t>(); v != kVersion)
    throw Error(where, "furniture model version " + std::to_string(v) + " (expected " + std::to_string(kVersion) + ")");
  FurnitureModel m;
  m.width = r.get<double>();
  m.depth = r.get<double>();
  m.height = r.get<double>();
  m.elevation = r.get<double>();
  const uint32_t nm = r.get_count(20);
  for (uint32_t i = 0; i < nm; ++i) {
    Material mat;
    mat.name = r.get_string();
    for (int c = 0; c < 3; ++c) mat.albedo[c] = r.get<float>();
    mat.texture = r.get_string();
    m.materials.push_back(mat);
  }
  const uint32_t nv = r.get_count(20);
  m.vertices.resize(nv);
  m.uvs.resize(nv);
  for (auto& v : m.vertices)
    for (int c = 0; c < 3; ++c) v[c] = r.get<float>();
  for (auto& uv : m.uvs)
    for (int c = 0; c < 2; ++c) uv[c] = r.get<float>();
  const uint32_t nt = r.get_count(16);
  m.triangles.resize(nt);
  for (auto& t : m.triangles)
    for (auto& k : t) {
      k = r.get<uint32_t>();
      if (k >= nv) throw Error(where, "furniture model: triangle names a missing vertex");
    }
  m.tri_material.resize(nt);
  for (int& mat : m.tri_material) {
    const uint32_t x = r.get<uint32_t>();
    if (x >= nm) throw Error(where, "furniture model: triangle names a missing material");
    mat = static_cast<int>(x);
  }
  if (r.pos != bytes.size()) throw Error(where, "furniture model: trailing bytes");
  return m;
}

}  // namespace toponav::sim
