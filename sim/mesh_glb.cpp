// mesh.glb: a TriangleMesh as glTF 2.0 binary, labels in node and mesh names. Written here (a
// direct glb writer: assimp's exporter copies its whole buffer on every accessor it appends, which
// grows quadratically with a furnished building's meshes), read back with assimp.
//
// Structure triangles are grouped into one glTF mesh per (region, object, material, flags), named
// "r<region>_o<object>_f<flags>". Each furniture model used by an instance is stored once, as one
// glTF mesh per material named "model<m>.<part> <catalogue id>|"; each instance is a node
// "i<instance>_r<region>_o<object>_f<flags>_m<m>" whose matrix places those meshes, one child node
// "p<part>" each (glTF's own instancing). Materials carry their albedo as base colour, their
// texture key as the image uri (not embedded: the furniture cache holds the images, see
// texture_store.h), and a non-zero pattern as a " @pattern=<n>" name suffix. UVs are TEXCOORD_0
// (glTF's v runs down the image: stored as 1 − v). World z-up becomes glTF y-up.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "core/atomic_file.h"
#include "core/input_path.h"
#include "sim/mesh_glb.h"
#include "sim/building_io.h"
#include "sim/error.h"

namespace toponav::sim {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kPatternTag = " @pattern=";

/// World (z-up) → glTF (y-up): (x, y, z) → (x, z, −y).
Eigen::Matrix4f gltf_T_world() {
  Eigen::Matrix4f c = Eigen::Matrix4f::Zero();
  c(0, 0) = 1;
  c(1, 2) = 1;
  c(2, 1) = -1;
  c(3, 3) = 1;
  return c;
}

Eigen::Matrix4f from_ai(const aiMatrix4x4& a) {
  Eigen::Matrix4f m;
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) m(r, c) = a[r][c];
  return m;
}

Eigen::Vector3f to_gltf(const Eigen::Vector3f& v) { return {v.x(), v.z(), -v.y()}; }
Eigen::Vector3f from_gltf(const aiVector3D& p) { return {p.x, -p.z, p.y}; }

/// The binary chunk and the JSON arrays that describe it.
struct GlbBuilder {
  std::string bin;
  json accessors = json::array(), views = json::array(), meshes = json::array();

  /// Appends raw 4-byte-aligned data as a buffer view; returns its index.
  int view(const void* data, size_t bytes, int target) {
    views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}, {"target", target}});
    bin.append(static_cast<const char*>(data), bytes);
    return static_cast<int>(views.size()) - 1;
  }
  int accessor(int view, int component, size_t count, const char* type) {
    accessors.push_back({{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}});
    return static_cast<int>(accessors.size()) - 1;
  }
  /// One single-primitive mesh: positions (world frame, converted), optional UVs, triangles.
  int mesh(const std::string& name, int material, const std::vector<Eigen::Vector3f>& positions,
           const std::vector<Eigen::Vector2f>& uvs, const std::vector<std::array<uint32_t, 3>>& faces) {
    std::vector<float> pos;
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
    for (const auto& v : positions) {
      const Eigen::Vector3f g = to_gltf(v);
      pos.insert(pos.end(), {g.x(), g.y(), g.z()});
      lo = lo.cwiseMin(g);
      hi = hi.cwiseMax(g);
    }
    const int p = accessor(view(pos.data(), 4 * pos.size(), 34962), 5126, positions.size(), "VEC3");
    accessors[p]["min"] = {lo.x(), lo.y(), lo.z()};  // glTF requires POSITION bounds
    accessors[p]["max"] = {hi.x(), hi.y(), hi.z()};
    json attributes = {{"POSITION", p}};
    if (!uvs.empty()) {
      std::vector<float> uv;
      for (const auto& t : uvs) uv.insert(uv.end(), {t.x(), 1.0f - t.y()});
      attributes["TEXCOORD_0"] = accessor(view(uv.data(), 4 * uv.size(), 34962), 5126, uvs.size(), "VEC2");
    }
    const int idx = accessor(view(faces.data(), 12 * faces.size(), 34963), 5125, 3 * faces.size(), "SCALAR");
    meshes.push_back({{"name", name},
                      {"primitives", {{{"attributes", attributes}, {"indices", idx}, {"material", material}, {"mode", 4}}}}});
    return static_cast<int>(meshes.size()) - 1;
  }
};

void write_glb(const fs::path& file, const json& doc, std::string bin) {
  std::string text = doc.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  auto u32 = [](std::string& s, uint32_t x) { s.append(reinterpret_cast<const char*>(&x), 4); };
  std::string out;
  u32(out, 0x46546C67u);  // "glTF"
  u32(out, 2u);
  u32(out, static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  u32(out, static_cast<uint32_t>(text.size()));
  u32(out, 0x4E4F534Au);  // "JSON"
  out += text;
  u32(out, static_cast<uint32_t>(bin.size()));
  u32(out, 0x004E4942u);  // "BIN"
  out += bin;
  toponav::write_file_atomically(file, out);  // its errors carry the system's reason (a full disk)
}

void check_mesh(const TriangleMesh& mesh, const fs::path& file) {
  const size_t nt = mesh.triangles.size();
  if (mesh.tri_region.size() != nt || mesh.tri_object.size() != nt || mesh.tri_material.size() != nt ||
      mesh.tri_flags.size() != nt)
    throw Error(file.string(), "mesh has per-triangle arrays of different lengths");
  for (size_t t = 0; t < nt; ++t) {
    if (mesh.tri_material[t] < 0 || static_cast<size_t>(mesh.tri_material[t]) >= std::max<size_t>(1, mesh.materials.size()))
      throw Error(file.string(), "triangle " + std::to_string(t) + " names material " +
                                     std::to_string(mesh.tri_material[t]) + " of " +
                                     std::to_string(mesh.materials.size()));
    for (uint32_t v : mesh.triangles[t])
      if (v >= mesh.vertices.size()) throw Error(file.string(), "triangle " + std::to_string(t) + " names a missing vertex");
  }
  for (const MeshInstance& inst : mesh.instances) {
    if (inst.model < 0 || static_cast<size_t>(inst.model) >= mesh.models.size())
      throw Error(file.string(), "an instance names model " + std::to_string(inst.model) + " of " +
                                     std::to_string(mesh.models.size()));
    if (inst.first_triangle + mesh.models[static_cast<size_t>(inst.model)].triangles.size() > nt)
      throw Error(file.string(), "an instance's triangles run past the mesh");
  }
  for (const MeshModel& m : mesh.models)
    for (int mat : m.tri_material)
      if (mat < 0 || static_cast<size_t>(mat) >= mesh.materials.size())
        throw Error(file.string(), "model " + m.name + " names a missing material");
}

}  // namespace

void write_mesh_glb(const TriangleMesh& mesh, const fs::path& file) {
  check_mesh(mesh, file);
  const size_t nt = mesh.triangles.size();
  const bool has_uvs = mesh.uvs.size() == mesh.vertices.size();
  std::vector<uint8_t> instanced(nt, 0);
  for (const MeshInstance& inst : mesh.instances)
    for (size_t t = 0; t < mesh.models[static_cast<size_t>(inst.model)].triangles.size(); ++t)
      instanced[inst.first_triangle + t] = 1;

  json materials = json::array(), textures = json::array(), images = json::array();
  std::map<std::string, int> texture_of;
  const size_t nm = std::max<size_t>(1, mesh.materials.size());
  for (size_t m = 0; m < nm; ++m) {
    const Material src = m < mesh.materials.size() ? mesh.materials[m] : Material{"default", {}, {}, 0};
    json pbr = {{"baseColorFactor", {src.albedo.x(), src.albedo.y(), src.albedo.z(), 1.0}},
                {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
    if (!src.texture.empty()) {
      auto [it, fresh] = texture_of.emplace(src.texture, static_cast<int>(textures.size()));
      if (fresh) {
        images.push_back({{"uri", src.texture}});
        textures.push_back({{"source", static_cast<int>(images.size()) - 1}});
      }
      pbr["baseColorTexture"] = {{"index", it->second}};
    }
    materials.push_back({{"name", src.pattern ? src.name + kPatternTag + std::to_string(src.pattern) : src.name},
                         {"pbrMetallicRoughness", pbr}});
  }

  GlbBuilder g;
  json nodes = json::array({{{"name", "building"}}});
  json children = json::array();
  auto add_node = [&](json node) {
    nodes.push_back(std::move(node));
    return static_cast<int>(nodes.size()) - 1;
  };
  // Structure: one mesh per (region, object, material, flags) group, three vertices a triangle.
  std::map<std::tuple<int, int, int, int>, std::vector<size_t>> groups;
  for (size_t t = 0; t < nt; ++t)
    if (!instanced[t]) groups[{mesh.tri_region[t], mesh.tri_object[t], mesh.tri_material[t], mesh.tri_flags[t]}].push_back(t);
  for (const auto& [key, tris] : groups) {
    const auto [region, object, material, flags] = key;
    std::vector<Eigen::Vector3f> pos;
    std::vector<Eigen::Vector2f> uv;
    std::vector<std::array<uint32_t, 3>> faces;
    for (size_t t : tris) {
      const uint32_t b = static_cast<uint32_t>(pos.size());
      for (uint32_t v : mesh.triangles[t]) {
        pos.push_back(mesh.vertices[v]);
        if (has_uvs) uv.push_back(mesh.uvs[v]);
      }
      faces.push_back({b, b + 1, b + 2});
    }
    char name[96];
    std::snprintf(name, sizeof name, "r%d_o%d_f%d", region, object, flags);
    children.push_back(add_node({{"name", name}, {"mesh", g.mesh(name, material, pos, uv, faces)}}));
  }
  // Models used by instances, renumbered densely in order of index: one mesh per material.
  std::vector<int> used(mesh.models.size(), -1);
  for (const MeshInstance& inst : mesh.instances) used[static_cast<size_t>(inst.model)] = 0;
  std::vector<std::vector<int>> model_meshes(mesh.models.size());
  int next_model = 0;
  for (size_t mi = 0; mi < mesh.models.size(); ++mi) {
    if (used[mi] < 0) continue;
    used[mi] = next_model++;
    const MeshModel& model = mesh.models[mi];
    std::map<int, std::vector<size_t>> by_material;
    for (size_t t = 0; t < model.triangles.size(); ++t) by_material[model.tri_material[t]].push_back(t);
    int part = 0;
    for (const auto& [material, tris] : by_material) {
      std::map<uint32_t, uint32_t> remap;
      std::vector<Eigen::Vector3f> pos;
      std::vector<Eigen::Vector2f> uv;
      std::vector<std::array<uint32_t, 3>> faces;
      for (size_t t : tris) {
        std::array<uint32_t, 3> f;
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = model.triangles[t][k];
          auto [it, fresh] = remap.emplace(v, static_cast<uint32_t>(pos.size()));
          if (fresh) {
            pos.push_back(model.vertices[v]);
            uv.push_back(v < model.uvs.size() ? model.uvs[v] : Eigen::Vector2f::Zero());
          }
          f[k] = it->second;
        }
        faces.push_back(f);
      }
      // '|' ends the id, whatever an importer appends to mesh names
      const std::string name = "model" + std::to_string(used[mi]) + "." + std::to_string(part++) + " " + model.name + "|";
      model_meshes[mi].push_back(g.mesh(name, material, pos, uv, faces));
    }
  }
  const Eigen::Matrix4f C = gltf_T_world();
  for (size_t k = 0; k < mesh.instances.size(); ++k) {
    const MeshInstance& inst = mesh.instances[k];
    char name[128];
    std::snprintf(name, sizeof name, "i%zu_r%d_o%d_f%d_m%d", k, inst.region, inst.object, inst.flags,
                  used[static_cast<size_t>(inst.model)]);
    const Eigen::Matrix4f T = C * inst.world_T_model.matrix() * C.transpose();  // C is a rotation
    json matrix = json::array();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) matrix.push_back(T(r, c));  // glTF: column-major
    json parts = json::array();
    const auto& pm = model_meshes[static_cast<size_t>(inst.model)];
    for (size_t p = 0; p < pm.size(); ++p) {
      char part[24];
      std::snprintf(part, sizeof part, "p%zu", p);
      parts.push_back(add_node({{"name", part}, {"mesh", pm[p]}}));
    }
    children.push_back(add_node({{"name", name}, {"matrix", matrix}, {"children", parts}}));
  }
  nodes[0]["children"] = children;

  json doc = {{"asset", {{"version", "2.0"}, {"generator", "toponav"}}},
              {"scene", 0},
              {"scenes", {{{"nodes", {0}}}}},
              {"nodes", nodes},
              {"meshes", g.meshes},
              {"materials", materials},
              {"accessors", g.accessors},
              {"bufferViews", g.views},
              {"buffers", {{{"byteLength", g.bin.size()}}}}};
  if (!images.empty()) {
    doc["images"] = images;
    doc["textures"] = textures;
  }
  write_glb(file, doc, std::move(g.bin));
}

namespace {

/// An instance node found while reading; instances are added after all structure, in order.
struct PendingInstance {
  int index, region, object, flags, model;
  Eigen::Matrix4f world;  //!< glTF frame
  const aiNode* node;
};

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, TriangleMesh& out,
             const std::vector<int>& material_map, std::vector<PendingInstance>& instances) {
  const aiMatrix4x4 world = parent * node->mTransformation;
  PendingInstance pi{};
  if (std::sscanf(node->mName.C_Str(), "i%d_r%d_o%d_f%d_m%d", &pi.index, &pi.region, &pi.object, &pi.flags,
                  &pi.model) == 5) {
    pi.world = from_ai(world);
    pi.node = node;
    instances.push_back(pi);
    return;  // its children are the model's parts, read by read_model
  } else {
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh* m = scene->mMeshes[node->mMeshes[i]];
      int region = -1, object = -1, flags = 0;
      const std::string name = m->mName.length ? m->mName.C_Str() : node->mName.C_Str();
      if (std::sscanf(name.c_str(), "r%d_o%d_f%d", &region, &object, &flags) != 3) region = object = -1, flags = 0;
      const uint32_t base = static_cast<uint32_t>(out.vertices.size());
      out.uvs.resize(base, Eigen::Vector2f::Zero());
      for (unsigned v = 0; v < m->mNumVertices; ++v) {
        out.vertices.push_back(from_gltf(world * m->mVertices[v]));
        out.uvs.push_back(m->HasTextureCoords(0) ? Eigen::Vector2f(m->mTextureCoords[0][v].x, m->mTextureCoords[0][v].y)
                                                 : Eigen::Vector2f::Zero());
      }
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiFace& face = m->mFaces[f];
        if (face.mNumIndices != 3) continue;
        out.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
        out.tri_region.push_back(region);
        out.tri_object.push_back(object);
        out.tri_material.push_back(material_map[m->mMaterialIndex]);
        out.tri_flags.push_back(static_cast<uint8_t>(flags));
      }
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], world, out, material_map, instances);
}

/// A model from the meshes of an instance node's part children (vertices stay in the model's frame).
MeshModel read_model(const aiScene* scene, const aiNode* node, const std::vector<int>& material_map) {
  MeshModel model;
  std::vector<unsigned> meshes;
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    for (unsigned i = 0; i < node->mChildren[c]->mNumMeshes; ++i) meshes.push_back(node->mChildren[c]->mMeshes[i]);
  for (unsigned mesh : meshes) {
    const aiMesh* m = scene->mMeshes[mesh];
    if (model.name.empty()) {
      const std::string name = m->mName.C_Str();
      const size_t space = name.find(' '), bar = name.rfind('|');
      model.name = space == std::string::npos ? name : name.substr(space + 1, bar == std::string::npos ? bar : bar - space - 1);
    }
    const uint32_t base = static_cast<uint32_t>(model.vertices.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      model.vertices.push_back(from_gltf(m->mVertices[v]));
      model.uvs.push_back(m->HasTextureCoords(0) ? Eigen::Vector2f(m->mTextureCoords[0][v].x, m->mTextureCoords[0][v].y)
                                                 : Eigen::Vector2f::Zero());
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;
      model.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      model.tri_material.push_back(material_map[m->mMaterialIndex]);
    }
  }
  return model;
}

}  // namespace

TriangleMesh read_mesh_glb(const fs::path& file) {
  if (!fs::exists(file)) throw Error(file.string(), "missing mesh");
  toponav::check_input_file(file, "mesh file");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_Triangulate);
  if (!scene || !scene->mRootNode)
    throw Error(file.string(), std::string("cannot read mesh: ") + importer.GetErrorString());
  TriangleMesh out;
  std::vector<int> material_map(scene->mNumMaterials, 0);
  for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
    const aiMaterial* am = scene->mMaterials[m];
    aiString name;
    am->Get(AI_MATKEY_NAME, name);
    aiColor4D col(0.7f, 0.7f, 0.7f, 1.0f);
    if (am->Get(AI_MATKEY_BASE_COLOR, col) != AI_SUCCESS) am->Get(AI_MATKEY_COLOR_DIFFUSE, col);
    Material mat;
    mat.name = name.C_Str();
    if (const size_t at = mat.name.rfind(kPatternTag); at != std::string::npos) {
      mat.pattern = std::atoi(mat.name.c_str() + at + std::char_traits<char>::length(kPatternTag));
      mat.name.resize(at);
    }
    mat.albedo = {col.r, col.g, col.b};
    aiString tex;
    if (am->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS || am->GetTexture(aiTextureType_BASE_COLOR, 0, &tex) == AI_SUCCESS)
      mat.texture = tex.C_Str();
    int index = -1;  // materials are unique by name (re-import adds an unnamed default one)
    for (size_t i = 0; i < out.materials.size(); ++i)
      if (out.materials[i].name == mat.name) index = static_cast<int>(i);
    if (index < 0) {
      index = static_cast<int>(out.materials.size());
      out.materials.push_back(mat);
    }
    material_map[m] = index;
  }
  std::vector<PendingInstance> instances;
  collect(scene, scene->mRootNode, aiMatrix4x4(), out, material_map, instances);
  std::sort(instances.begin(), instances.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  const Eigen::Matrix4f C = gltf_T_world();
  std::map<int, int> model_index;  // file's model number → out.models index
  for (const PendingInstance& pi : instances) {
    auto it = model_index.find(pi.model);
    if (it == model_index.end()) {
      out.models.push_back(read_model(scene, pi.node, material_map));
      it = model_index.emplace(pi.model, static_cast<int>(out.models.size()) - 1).first;
    }
    Eigen::Affine3f world_T_model(C.transpose() * pi.world * C);
    out.add_instance(it->second, world_T_model, pi.region, pi.object, static_cast<uint8_t>(pi.flags));
  }
  if (out.triangles.empty()) throw Error(file.string(), "mesh has no triangles");
  if (const std::string why = out.coordinate_problem(); !why.empty()) throw Error(file.string(), why);
  return out;
}

}  // namespace toponav::sim
