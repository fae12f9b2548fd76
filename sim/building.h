#pragma once
/// @file
/// @brief A building in memory: navigation graph, regions, floors, objects and (optionally) its mesh.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/region_codes.h"

namespace toponav::sim {

class TextureStore;

/// @brief Axis-aligned box in the world frame (z-up, metres).
struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  //!< m
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  //!< m
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  Eigen::Vector3d size() const { return max - min; }
  double volume() const { Eigen::Vector3d s = size(); return s.x() * s.y() * s.z(); }
};

/// @brief One panorama location, as a MatterSim connectivity entry plus its region label.
struct Viewpoint {
  std::string id;                                       //!< image_id
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   //!< camera centre (pose translation), m
  double height = 1.5;       //!< camera height above the floor, m
  bool included = true;      //!< MatterSim's `included`
  int region_index = -1;     //!< region_index from vp2room_label.json; -1 when unlabelled
  char region_code = 0;      //!< one-letter MP3D code; 0 when unlabelled
};

/// @brief MatterSim's navigation graph: viewpoints plus dense `unobstructed`/`visible` matrices.
struct NavGraph {
  std::vector<Viewpoint> viewpoints;
  std::vector<std::vector<uint8_t>> unobstructed;  //!< N×N, 1 = navigable hop
  std::vector<std::vector<uint8_t>> visible;       //!< N×N, 1 = line of sight

  int size() const { return static_cast<int>(viewpoints.size()); }
  /// @brief Navigable neighbours of i: `unobstructed` and both ends `included`.
  std::vector<int> neighbours(int i) const;
  /// @brief Index of a viewpoint id, or nullopt.
  std::optional<int> find(const std::string& id) const;
  /// @brief Resizes the matrices to N×N zeros for the current viewpoints.
  void reset_matrices();
};

/// @brief A room (MP3D region).
struct Region {
  int index = 0;          //!< region_index as written in vp2room_label.json
  char code = kOtherRoomCode;  //!< MP3D one-letter code
  int floor = 0;          //!< floor index (lowest floor of a stair)
  Box box;                //!< bounding box of its free space, m
};

/// @brief A storey of a building with geometry.
struct Floor {
  int index = 0;
  double z_floor = 0.0;    //!< floor surface height, m
  double z_ceiling = 2.7;  //!< ceiling height, m
};

/// @brief A furniture object (an object goal candidate).
struct Object {
  int id = 0;             //!< unique within the building (REVERIE's objId)
  std::string cls;        //!< class name, e.g. "bed"
  int region = -1;        //!< region index it stands in
  Box box;                //!< m
  /// Furniture catalogue ids drawn in the box, side by side along its width (a kitchen counter
  /// is a row of cabinets); empty = drawn as a plain box.
  std::vector<std::string> models;
  double heading = 0.0;   //!< radians, MatterSim convention: the direction its front faces
};

/// @brief A surface material: name, diffuse albedo (linear RGB, 0..1), and optionally an image
/// texture (modulating the albedo through the mesh's UVs) or a procedural pattern.
///
/// Texture images: `mesh.textures->find(material.texture)` (sim/render/texture_store.h) gives
/// the decoded RGB8 image of a key, loaded once per store; nullptr when the key's file is missing
/// (shade with the albedo alone then). Furniture keys look like "furniture/<hash>.png" and resolve
/// in the furniture cache (sim/furniture/cache.h), so a building's mesh.glb stays small and loads
/// anywhere; its textures show where the same cache is.
/// UVs address an image with (0, 0) at its bottom-left corner and v growing upwards (OBJ and
/// OpenGL convention: pixel column u·W, row (1 − v)·H from the top), and repeat outside [0, 1].
struct Material {
  std::string name;
  Eigen::Vector3f albedo = Eigen::Vector3f::Constant(0.7f);
  std::string texture;  //!< image texture key (see the texture store); "" = none
  int pattern = 0;      //!< procedural pattern id (0 = plain); meaning owned by the renderer
};

/// Triangle flags.
enum TriangleFlags : uint8_t {
  kTriPassable = 1,  //!< drawn but does not block navigability rays (door leaves)
};

/// @brief Geometry shared by every placement of one furniture model, in the model's own frame.
/// Materials index the owning TriangleMesh's `materials`.
struct MeshModel {
  std::string name;                                //!< catalogue id, e.g. "Blend Swap CC-0#bed1"
  std::vector<Eigen::Vector3f> vertices;           //!< model frame (see the furniture cache)
  std::vector<Eigen::Vector2f> uvs;                //!< per vertex, same size as vertices
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<int> tri_material;                   //!< index into TriangleMesh::materials
};

/// @brief One placement of a MeshModel. Its triangles are also present, transformed, in the
/// mesh's flat arrays at [first_triangle, first_triangle + model triangles), in model order.
struct MeshInstance {
  int model = -1;                  //!< index into TriangleMesh::models
  Eigen::Affine3f world_T_model = Eigen::Affine3f::Identity();  //!< may scale (catalogue size)
  int region = -1;
  int object = -1;
  uint8_t flags = 0;               //!< TriangleFlags of all its triangles
  uint32_t first_triangle = 0;     //!< index of its first triangle in the flat arrays
  uint32_t first_vertex = 0;       //!< index of its first vertex in the flat arrays
};

/// @brief A triangle soup with per-triangle region, object, material and flags.
///
/// The flat arrays always hold every triangle, furniture included, so every consumer may index
/// them by triangle. Furniture placed with add_instance() is also recorded as an instance of a
/// shared model: RayScene traces the models once each (Embree instances) and mesh.glb stores
/// each model once; hits still report indices into the flat arrays.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;               //!< world frame, m
  std::vector<Eigen::Vector2f> uvs;                    //!< per vertex; empty = no UVs (else one per vertex)
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<int> tri_region;    //!< region index, -1 for none
  std::vector<int> tri_object;    //!< object id, -1 for structure
  std::vector<int> tri_material;  //!< index into materials
  std::vector<uint8_t> tri_flags; //!< TriangleFlags
  std::vector<Material> materials;
  std::vector<MeshModel> models;        //!< furniture models used by instances
  std::vector<MeshInstance> instances;  //!< placements, in the order they were added
  /// Where the materials' texture keys resolve: set by whoever made the mesh (the furniture
  /// library's store, or the one passed to load_building), never written to mesh.glb. nullptr:
  /// only absolute-path keys resolve (the renderer then uses a store of its own).
  std::shared_ptr<TextureStore> textures;

  size_t num_triangles() const { return triangles.size(); }
  /// @brief Appends a quad (v0,v1,v2,v3 counter-clockwise seen from the front). Its UVs are
  /// metres along the edges v0→v1 and v0→v3, so a texture on a wall repeats once per metre.
  void add_quad(const Eigen::Vector3f& v0, const Eigen::Vector3f& v1, const Eigen::Vector3f& v2,
                const Eigen::Vector3f& v3, int region, int object, int material, uint8_t flags = 0);
  /// @brief Appends the 12 triangles of an axis-aligned box (outward faces).
  void add_box(const Box& box, int region, int object, int material, uint8_t flags = 0);
  /// @brief Index of a material by name, adding it when absent.
  int material(const std::string& name, const Eigen::Vector3f& albedo);
  /// @brief Index of a model by name, or -1.
  int find_model(const std::string& name) const;
  /// @brief Places models[model] with world_T_model: records the instance and appends its
  /// transformed triangles (with UVs, region, object, its materials and flags) to the flat arrays.
  /// @return the instance's index
  int add_instance(int model, const Eigen::Affine3f& world_T_model, int region, int object,
                   uint8_t flags = 0);
  /// @brief Index of the instance whose triangles include `triangle`, or -1 (structure).
  int instance_of(size_t triangle) const;
  /// @brief Why the mesh cannot be traced ("a vertex (1e+20, 1e+20, 1e+20) lies beyond 1e6 m"; a
  /// far or non-finite vertex aborts Embree's ray queries), or "" when every vertex is finite and
  /// within 1e6 m. Every reader of a mesh file checks this once.
  std::string coordinate_problem() const;
};

/// @brief Everything known about one building.
struct Building {
  std::string id;
  NavGraph nav;
  std::vector<Region> regions;    //!< empty for graph-only buildings without building.json
  std::vector<Floor> floors;
  std::vector<Object> objects;
  std::optional<TriangleMesh> mesh;  //!< absent for graph-only buildings
  double camera_height = 1.5;     //!< m above the floor

  bool has_geometry() const { return mesh.has_value(); }
  /// @brief Region record by region index, or nullptr.
  const Region* find_region(int index) const;
  /// @brief Region code of a region index: from regions, else from viewpoint labels; 0 if unknown.
  char region_code(int index) const;
};

}  // namespace toponav::sim
