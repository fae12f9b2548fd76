#include "sim/furniture/sh3f_model.h"

#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <vector>

#include "sim/error.h"
#include "sim/furniture/zip_archive.h"

namespace toponav::sim {
namespace {

/// "a/b/../c/./d" → "a/c/d"; backslashes (Windows MTL paths) become slashes.
std::string normalise_path(std::string p) {
  std::replace(p.begin(), p.end(), '\\', '/');
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= p.size()) {
    const size_t end = std::min(p.find('/', start), p.size());
    const std::string part = p.substr(start, end - start);
    if (part == "..") {
      if (!parts.empty()) parts.pop_back();
    } else if (!part.empty() && part != ".") {
      parts.push_back(part);
    }
    start = end + 1;
  }
  std::string out;
  for (const auto& s : parts) out += (out.empty() ? "" : "/") + s;
  return out;
}

std::string dir_of(const std::string& p) {
  const size_t s = p.rfind('/');
  return s == std::string::npos ? std::string() : p.substr(0, s + 1);
}

class StringStream : public Assimp::IOStream {
 public:
  explicit StringStream(std::string bytes) : bytes_(std::move(bytes)) {}
  size_t Read(void* buf, size_t size, size_t count) override {
    if (size == 0) return 0;
    const size_t n = std::min(count, (bytes_.size() - pos_) / size);
    std::memcpy(buf, bytes_.data() + pos_, n * size);
    pos_ += n * size;
    return n;
  }
  size_t Write(const void*, size_t, size_t) override { return 0; }
  aiReturn Seek(size_t offset, aiOrigin origin) override {
    const size_t base = origin == aiOrigin_SET ? 0 : origin == aiOrigin_CUR ? pos_ : bytes_.size();
    if (base + offset > bytes_.size()) return AI_FAILURE;
    pos_ = base + offset;
    return AI_SUCCESS;
  }
  size_t Tell() const override { return pos_; }
  size_t FileSize() const override { return bytes_.size(); }
  void Flush() override {}

 private:
  std::string bytes_;
  size_t pos_ = 0;
};

/// Lets assimp open the OBJ and its MTL files inside the zip.
class ZipIOSystem : public Assimp::IOSystem {
 public:
  explicit ZipIOSystem(const ZipArchive& zip) : zip_(zip) {}
  bool Exists(const char* file) const override { return zip_.contains(normalise_path(file)); }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (mode && std::strchr(mode, 'w')) return nullptr;
    const std::string name = normalise_path(file);
    if (!zip_.contains(name)) return nullptr;
    return new StringStream(zip_.read(name));
  }
  void Close(Assimp::IOStream* f) override { delete f; }

 private:
  const ZipArchive& zip_;
};

}  // namespace

FurnitureModel load_sh3f_model(const ZipArchive& zip, const CatalogueEntry& e, const TextureSink& textures) {
  const std::string where = zip.path().string() + ":" + e.model;
  Assimp::Importer importer;
  importer.SetIOHandler(new ZipIOSystem(zip));  // the importer owns and deletes it
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      e.model, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                   aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) throw Error(where, std::string("cannot read model: ") + importer.GetErrorString());

  FurnitureModel m;
  m.id = e.id;
  m.width = e.width;
  m.depth = e.depth;
  m.height = e.height;
  m.elevation = e.elevation;
  // Materials: assimp's index → ours (-1 = dropped); textures stored once per path.
  std::vector<int> mat_map(scene->mNumMaterials, -1);
  std::map<std::string, std::string> texture_keys;
  const std::string base = dir_of(e.model);
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    const aiMaterial* am = scene->mMaterials[i];
    float opacity = 1.0f;
    am->Get(AI_MATKEY_OPACITY, opacity);
    if (opacity < 0.5f) continue;
    Material mat;
    aiString name;
    am->Get(AI_MATKEY_NAME, name);
    mat.name = name.C_Str();
    aiColor4D kd(0.7f, 0.7f, 0.7f, 1.0f);
    am->Get(AI_MATKEY_COLOR_DIFFUSE, kd);
    mat.albedo = Eigen::Vector3f(kd.r, kd.g, kd.b).cwiseMax(0.0f).cwiseMin(1.0f);
    aiString tex;
    if (am->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS && tex.length > 0) {
      const std::string path = normalise_path(base + tex.C_Str());
      if (zip.contains(path)) {
        auto it = texture_keys.find(path);
        if (it == texture_keys.end()) it = texture_keys.emplace(path, textures(zip.read(path), path)).first;
        mat.texture = it->second;
        // A texture under a black diffuse colour would vanish; Sweet Home 3D shows the image.
        if (!mat.texture.empty() && mat.albedo.maxCoeff() < 0.05f) mat.albedo.setOnes();
      }
    }
    mat_map[i] = static_cast<int>(m.materials.size());
    m.materials.push_back(mat);
  }

  // Sweet Home 3D frame (x right, y up, z towards the viewer = the front) → ours (z up, front +y):
  // (x, y, z) → (−x, z, y), a proper rotation (no mirror), after the catalogue's modelRotation.
  const Eigen::Matrix3d to_ours = (Eigen::Matrix3d() << -1, 0, 0, 0, 0, 1, 0, 1, 0).finished() * e.model_rotation;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* am = scene->mMeshes[mi];
    const int mat = mat_map[am->mMaterialIndex];
    if (mat < 0 || !(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const uint32_t first = static_cast<uint32_t>(m.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      m.vertices.push_back((to_ours * Eigen::Vector3d(p.x, p.y, p.z)).cast<float>());
      if (am->HasTextureCoords(0))
        m.uvs.emplace_back(am->mTextureCoords[0][v].x, am->mTextureCoords[0][v].y);
      else
        m.uvs.emplace_back(0.0f, 0.0f);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      m.triangles.push_back({first + face.mIndices[0], first + face.mIndices[1], first + face.mIndices[2]});
      m.tri_material.push_back(mat);
    }
  }
  if (m.triangles.empty()) throw Error(where, "model has no (opaque) triangles");

  // Into the unit box: the catalogue size is the bounding box of the rotated model.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (const auto& t : m.triangles)
    for (uint32_t k : t) {
      lo = lo.cwiseMin(m.vertices[k]);
      hi = hi.cwiseMax(m.vertices[k]);
    }
  const Eigen::Vector3f extent = (hi - lo).cwiseMax(1e-6f);
  const Eigen::Vector3f offset(0.5f * (lo.x() + hi.x()), 0.5f * (lo.y() + hi.y()), lo.z());
  for (auto& v : m.vertices) v = (v - offset).cwiseQuotient(extent);
  return m;
}

}  // namespace toponav::sim
