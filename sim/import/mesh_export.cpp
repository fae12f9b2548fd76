#include "sim/import/mesh_export.h"

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <map>

#include "sim/error.h"

namespace toponav::sim {
namespace fs = std::filesystem;

namespace {

aiVector3D to_file(const Eigen::Vector3d& w, char up) {
  return up == 'y' ? aiVector3D(static_cast<float>(w.x()), static_cast<float>(w.z()), static_cast<float>(-w.y()))
                   : aiVector3D(static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()));
}

}  // namespace

void export_mesh_parts(const std::vector<MeshPart>& parts, const fs::path& file,
                       const std::string& format_id, char up) {
  for (size_t p = 0; p < parts.size(); ++p)
    if (parts[p].parent >= static_cast<int>(p) || parts[p].parent < -1)
      throw Error(file.string(), "part '" + parts[p].name + "' names a parent that does not precede it");
  aiScene scene;
  scene.mRootNode = new aiNode("scene");
  // Materials shared across parts by name and colour.
  std::map<std::pair<std::string, std::tuple<float, float, float>>, unsigned> mat_index;
  std::vector<aiMaterial*> materials;
  std::vector<aiMesh*> meshes;
  std::vector<aiNode*> nodes;
  std::vector<std::vector<aiNode*>> children(parts.size() + 1);  // last = root
  for (size_t p = 0; p < parts.size(); ++p) {
    const MeshPart& part = parts[p];
    auto* node = new aiNode(part.name);
    const aiVector3D t = to_file(part.offset, up);
    node->mTransformation = aiMatrix4x4();
    node->mTransformation.a4 = t.x;
    node->mTransformation.b4 = t.y;
    node->mTransformation.c4 = t.z;
    nodes.push_back(node);
    children[part.parent < 0 ? parts.size() : part.parent].push_back(node);

    const TriangleMesh& m = part.mesh;
    std::map<int, std::vector<size_t>> by_material;
    for (size_t tri = 0; tri < m.triangles.size(); ++tri) by_material[m.tri_material[tri]].push_back(tri);
    std::vector<unsigned> mine;
    for (const auto& [material, tris] : by_material) {
      const Material src = material >= 0 && material < static_cast<int>(m.materials.size())
                               ? m.materials[material]
                               : Material{"default", Eigen::Vector3f::Constant(0.7f), "", 0};
      const auto key = std::make_pair(src.name, std::make_tuple(src.albedo.x(), src.albedo.y(), src.albedo.z()));
      auto it = mat_index.find(key);
      if (it == mat_index.end()) {
        auto* mat = new aiMaterial();
        aiString name(src.name);
        mat->AddProperty(&name, AI_MATKEY_NAME);
        aiColor4D col(src.albedo.x(), src.albedo.y(), src.albedo.z(), 1.0f);
        mat->AddProperty(&col, 1, AI_MATKEY_COLOR_DIFFUSE);
        mat->AddProperty(&col, 1, AI_MATKEY_BASE_COLOR);
        it = mat_index.emplace(key, static_cast<unsigned>(materials.size())).first;
        materials.push_back(mat);
      }
      auto* mesh = new aiMesh();
      mesh->mName = aiString(by_material.size() == 1 ? part.name : part.name + "_" + src.name);
      mesh->mMaterialIndex = it->second;
      mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
      mesh->mNumVertices = static_cast<unsigned>(3 * tris.size());
      mesh->mVertices = new aiVector3D[mesh->mNumVertices];
      mesh->mNumFaces = static_cast<unsigned>(tris.size());
      mesh->mFaces = new aiFace[mesh->mNumFaces];
      for (size_t f = 0; f < tris.size(); ++f) {
        aiFace& face = mesh->mFaces[f];
        face.mNumIndices = 3;
        face.mIndices = new unsigned[3];
        for (int k = 0; k < 3; ++k) {
          mesh->mVertices[3 * f + k] = to_file(m.vertices[m.triangles[tris[f]][k]].cast<double>(), up);
          face.mIndices[k] = static_cast<unsigned>(3 * f + k);
        }
      }
      mine.push_back(static_cast<unsigned>(meshes.size()));
      meshes.push_back(mesh);
    }
    node->mNumMeshes = static_cast<unsigned>(mine.size());
    node->mMeshes = mine.empty() ? nullptr : new unsigned[mine.size()];
    std::copy(mine.begin(), mine.end(), node->mMeshes);
  }
  auto attach = [](aiNode* parent, const std::vector<aiNode*>& kids) {
    parent->mNumChildren = static_cast<unsigned>(kids.size());
    parent->mChildren = kids.empty() ? nullptr : new aiNode*[kids.size()];
    for (size_t k = 0; k < kids.size(); ++k) parent->mChildren[k] = kids[k], kids[k]->mParent = parent;
  };
  attach(scene.mRootNode, children[parts.size()]);
  for (size_t p = 0; p < parts.size(); ++p) attach(nodes[p], children[p]);
  if (materials.empty()) {
    auto* mat = new aiMaterial();
    aiString name("default");
    mat->AddProperty(&name, AI_MATKEY_NAME);
    materials.push_back(mat);
  }
  scene.mNumMaterials = static_cast<unsigned>(materials.size());
  scene.mMaterials = new aiMaterial*[materials.size()];
  std::copy(materials.begin(), materials.end(), scene.mMaterials);
  scene.mNumMeshes = static_cast<unsigned>(meshes.size());
  scene.mMeshes = meshes.empty() ? nullptr : new aiMesh*[meshes.size()];
  std::copy(meshes.begin(), meshes.end(), scene.mMeshes);

  Assimp::Exporter exporter;
  if (exporter.Export(&scene, format_id, file.string()) != AI_SUCCESS)
    throw Error(file.string(), std::string("export failed: ") + exporter.GetErrorString());
}

}  // namespace toponav::sim
