#include "sim/import/mesh_load.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "core/input_path.h"
#include "sim/error.h"
#include "sim/import/mesh_import.h"

namespace toponav::sim {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// assimp's messages may span lines; our errors are one line.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "unknown error" : s;
}

/// Role of the geometry under a node, inherited by its children.
struct Role {
  bool door = false;
  bool stair = false;
};

struct Collector {
  const aiScene* scene;
  char up;
  std::vector<int> material_map;  //!< assimp material → mesh material
  LoadedMesh out;
  bool have_bounds = false;
  bool undo_root = false;  //!< the root's transform is assimp's own z-up → y-up turn: not the file's

  /// One material per quantised vertex colour: scans (PLY) carry colour only per vertex.
  int colour_material(const aiColor4D& c) {
    auto q = [](float x) { return std::clamp(static_cast<int>(x * 7.0f + 0.5f), 0, 7); };
    const int r = q(c.r), g = q(c.g), b = q(c.b);
    char name[32];
    std::snprintf(name, sizeof name, "vertex_colour_%d%d%d", r, g, b);
    return out.mesh.material(name, Eigen::Vector3f(r / 7.0f, g / 7.0f, b / 7.0f));
  }

  void add_mesh(const aiMesh* m, const aiMatrix4x4& world, const Role& role) {
    TriangleMesh& mesh = out.mesh;
    const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D p = world * m->mVertices[v];
      const Eigen::Vector3d src(p.x, p.y, p.z);
      if (!have_bounds) out.source_bounds.min = out.source_bounds.max = src, have_bounds = true;
      out.source_bounds.min = out.source_bounds.min.cwiseMin(src);
      out.source_bounds.max = out.source_bounds.max.cwiseMax(src);
      mesh.vertices.push_back(source_to_world(src, up).cast<float>());
    }
    // A mirroring transform turns the faces inside out; swap two corners to keep their front.
    const bool mirrored = world.Determinant() < 0;
    const bool coloured = m->HasVertexColors(0);
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not surfaces
      uint32_t a = face.mIndices[0], b = face.mIndices[1], c = face.mIndices[2];
      if (mirrored) std::swap(b, c);
      mesh.triangles.push_back({base + a, base + b, base + c});
      mesh.tri_region.push_back(-1);
      mesh.tri_object.push_back(-1);
      int material = material_map[m->mMaterialIndex];
      if (coloured) {
        const aiColor4D* col = m->mColors[0];
        aiColor4D mean = col[a];
        mean += col[b];
        mean += col[c];
        material = colour_material(mean * (1.0f / 3.0f));
      }
      mesh.tri_material.push_back(material);
      mesh.tri_flags.push_back(role.door ? kTriPassable : 0);
      out.tri_stair.push_back(role.stair ? 1 : 0);
    }
  }

  void walk(const aiNode* node, const aiMatrix4x4& parent, Role role) {
    const bool own = !(undo_root && node == scene->mRootNode);
    const aiMatrix4x4 world = own ? parent * node->mTransformation : parent;
    if (names_door(node->mName.C_Str())) role.door = true;
    if (names_stair(node->mName.C_Str())) role.stair = true;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) add_mesh(scene->mMeshes[node->mMeshes[i]], world, role);
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], world, role);
  }
};

/// Materials by name and diffuse colour; equal names with different colours stay apart.
std::vector<int> read_materials(const aiScene* scene, TriangleMesh& mesh) {
  std::vector<int> map(scene->mNumMaterials, 0);
  for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
    aiString name;
    scene->mMaterials[m]->Get(AI_MATKEY_NAME, name);
    aiColor4D col(0.7f, 0.7f, 0.7f, 1.0f);
    if (scene->mMaterials[m]->Get(AI_MATKEY_BASE_COLOR, col) != AI_SUCCESS)
      scene->mMaterials[m]->Get(AI_MATKEY_COLOR_DIFFUSE, col);
    const Eigen::Vector3f albedo(col.r, col.g, col.b);
    std::string key = name.length ? name.C_Str() : "material";
    for (int k = 2; ; ++k) {
      const int idx = mesh.material(key, albedo);
      if (mesh.materials[idx].albedo.isApprox(albedo)) {
        map[m] = idx;
        break;
      }
      key = std::string(name.C_Str()) + "#" + std::to_string(k);
    }
  }
  if (mesh.materials.empty()) mesh.material("default", Eigen::Vector3f::Constant(0.7f));
  return map;
}

/// assimp's IFC importer turns the file's z-up frame to y-up (a rotation of -90° about x on the
/// root node), which no BIM tool shows. True for that rotation (to float precision).
bool is_y_up_turn(const aiMatrix4x4& m) {
  const float want[4][4] = {{1, 0, 0, 0}, {0, 0, 1, 0}, {0, -1, 0, 0}, {0, 0, 0, 1}};
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c)
      if (std::abs(m[r][c] - want[r][c]) > 1e-6f) return false;
  return true;
}

bool is_ifc(const fs::path& file) {
  const std::string ext = lower(file.extension().string());
  return ext == ".ifc" || ext == ".ifczip";
}

}  // namespace

bool names_door(std::string_view name) { return lower(name).find("door") != std::string::npos; }

bool names_stair(std::string_view name) { return lower(name).find("stair") != std::string::npos; }

LoadedMesh load_mesh_file(const fs::path& file, char up) {
  toponav::check_input_file(file, "mesh file");
  if (!fs::is_regular_file(file)) throw Error(file.string(), "cannot read mesh: no such file");
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw Error(file.string(), "cannot read mesh: " + one_line(importer.GetErrorString()));
  Collector c{scene, up, {}, {}};
  c.undo_root = is_ifc(file) && is_y_up_turn(scene->mRootNode->mTransformation);
  c.material_map = read_materials(scene, c.out.mesh);
  c.walk(scene->mRootNode, aiMatrix4x4(), Role{});
  if (c.out.mesh.triangles.empty()) throw Error(file.string(), "mesh has no triangles");
  if (const std::string why = c.out.mesh.coordinate_problem(); !why.empty()) throw Error(file.string(), why);
  return std::move(c.out);
}

}  // namespace toponav::sim
