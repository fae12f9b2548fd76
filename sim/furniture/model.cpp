#include "sim/furniture/model.h"

#include <cstring>

#include "core/bytes.h"
#include "sim/error.h"

namespace toponav::sim {
namespace {

constexpr char kMagic[4] = {'T', 'N', 'F', 'M'};
constexpr uint32_t kVersion = 1;

std::string short_model(size_t) { return "truncated furniture model"; }

}  // namespace

std::string encode_furniture_model(const FurnitureModel& m) {
  std::string out(kMagic, 4);
  put_bytes(out, kVersion);
  for (double x : {m.width, m.depth, m.height, m.elevation}) put_bytes(out, x);
  put_bytes(out, static_cast<uint32_t>(m.materials.size()));
  for (const Material& mat : m.materials) {
    put_string(out, mat.name);
    for (int c = 0; c < 3; ++c) put_bytes(out, mat.albedo[c]);
    put_string(out, mat.texture);
  }
  put_bytes(out, static_cast<uint32_t>(m.vertices.size()));
  for (const auto& v : m.vertices)
    for (int c = 0; c < 3; ++c) put_bytes(out, v[c]);
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector2f uv = i < m.uvs.size() ? m.uvs[i] : Eigen::Vector2f::Zero();
    put_bytes(out, uv.x());
    put_bytes(out, uv.y());
  }
  put_bytes(out, static_cast<uint32_t>(m.triangles.size()));
  for (const auto& t : m.triangles)
    for (uint32_t k : t) put_bytes(out, k);
  for (int mat : m.tri_material) put_bytes(out, static_cast<uint32_t>(mat));
  return out;
}

FurnitureModel decode_furniture_model(const std::string& bytes, const std::string& where) {
  ByteReader r(bytes, 0, bytes.size(), where, short_model);
  if (std::memcmp(r.take(4), kMagic, 4) != 0) throw Error(where, "not a furniture model (bad magic)");
  if (const uint32_t v = r.get<uint32_t>(); v != kVersion)
    throw Error(where, "furniture model version " + std::to_string(v) + " (expected " + std::to_string(kVersion) + ")");
  FurnitureModel m;
  m.width = r.get<double>();
  m.depth = r.get<double>();
  m.height = r.get<double>();
  m.elevation = r.get<double>();
  const uint32_t nm = r.count(20);
  for (uint32_t i = 0; i < nm; ++i) {
    Material mat;
    mat.name = r.str();
    for (int c = 0; c < 3; ++c) mat.albedo[c] = r.get<float>();
    mat.texture = r.str();
    m.materials.push_back(mat);
  }
  const uint32_t nv = r.count(20);
  m.vertices.resize(nv);
  m.uvs.resize(nv);
  for (auto& v : m.vertices)
    for (int c = 0; c < 3; ++c) v[c] = r.get<float>();
  for (auto& uv : m.uvs)
    for (int c = 0; c < 2; ++c) uv[c] = r.get<float>();
  const uint32_t nt = r.count(16);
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
  if (r.left() != 0) throw Error(where, "furniture model: trailing bytes");
  return m;
}

}  // namespace toponav::sim
