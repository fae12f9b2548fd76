// Furniture: catalogue parsing, the deterministic model cache, decimation, placement with
// catalogue sizes, instanced ray casting against the flat reference, and mesh.glb with instances.
// Uses the tiny fixture catalogue tests/resources/furniture/fixture.sh3f
// (scripts/make-furniture-fixture.py), never the sweethome3d-furniture package.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <algorithm>
#include <map>
#include <set>

#include "sim/building_io.h"
#include "sim/mesh_glb.h"
#include "sim/error.h"
#include "sim/furniture/placement.h"
#include "sim/furniture/cache.h"
#include "sim/furniture/catalogue.h"
#include "sim/furniture/library.h"
#include "sim/procgen/generator.h"
#include "sim/furniture/simplify.h"
#include "sim/ray_scene.h"
#include "sim/rng.h"
#include "sim/render/texture_store.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav::sim;
namespace fs = std::filesystem;

namespace {

const fs::path kFixtureDir = fs::path(TOPONAV_TEST_RESOURCES) / "furniture";
const char* kBed = "Blend Swap CC-0#bed1";
const char* kToilet = "Blend Swap CC-0#toiletsUnit";
const char* kFridge = "Blend Swap CC-0#refrigerator";
const char* kCot = "Blend Swap CC-0#babyRockingBed";
/// Shared by the tests of every process ctest starts: built once, never removed (the cache's own
/// atomic build makes concurrent first uses safe).
const fs::path kLibraryCache = fs::path(TOPONAV_TEST_OUTPUT) / "furniture_library_cache";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "furniture" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out[fs::relative(e.path(), root).string()] = slurp(e.path());
  return out;
}

FurnitureCacheConfig fixture_config(const fs::path& root) {
  FurnitureCacheConfig cfg;
  cfg.catalogue_dir = kFixtureDir;
  cfg.root = root;
  cfg.model_ids = toponav::test::shipped_furniture_table().model_ids();
  return cfg;
}

/// The fixture's library, built once into its own cache.
const FurnitureLibrary& fixture_library() {
  static const FurnitureLibrary lib = FurnitureLibrary::from_cache(toponav::test::shipped_furniture_table(), kFixtureDir, kLibraryCache);
  return lib;
}

/// A generated building furnished from the fixture.
const Building& fixture_building() {
  static const Building b = generate_building("train", 4, 1, fixture_library());
  return b;
}

/// A dense grid of n × n quads in the unit box, two materials, UVs = xy.
FurnitureModel grid_model(int n) {
  FurnitureModel m;
  m.materials = {Material{"a", {0.5f, 0.5f, 0.5f}, "", 0}, Material{"b", {0.9f, 0.2f, 0.2f}, "", 0}};
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float x = static_cast<float>(i) / n, y = static_cast<float>(j) / n;
      m.vertices.emplace_back(x - 0.5f, y - 0.5f, 0.5f + 0.1f * std::sin(6 * x) * std::cos(5 * y));
      m.uvs.emplace_back(x, y);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      const int mat = i < n / 2 ? 0 : 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
      m.tri_material.insert(m.tri_material.end(), {mat, mat});
    }
  return m;
}

/// `count` tiny disconnected cubes: a soup edge collapses cannot shrink.
FurnitureModel soup_model(int count) {
  FurnitureModel m;
  m.materials = {Material{"a", {0.5f, 0.5f, 0.5f}, "", 0}};
  Rng rng(7);
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3f c(static_cast<float>(rng.uniform(-0.45, 0.45)), static_cast<float>(rng.uniform(-0.45, 0.45)),
                            static_cast<float>(rng.uniform(0.05, 0.95)));
    const uint32_t b = static_cast<uint32_t>(m.vertices.size());
    for (int v = 0; v < 8; ++v) {
      m.vertices.push_back(c + 0.01f * Eigen::Vector3f(v & 1 ? 1 : -1, v & 2 ? 1 : -1, v & 4 ? 1 : -1));
      m.uvs.emplace_back(0.0f, 0.0f);
    }
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
      m.triangles.push_back({b + f[0], b + f[1], b + f[2]});
      m.triangles.push_back({b + f[0], b + f[2], b + f[3]});
      m.tri_material.insert(m.tri_material.end(), {0, 0});
    }
  }
  return m;
}

bool overlap(const Box& a, const Box& b) {
  return a.min.x() < b.max.x() - 1e-9 && b.min.x() < a.max.x() - 1e-9 && a.min.y() < b.max.y() - 1e-9 &&
         b.min.y() < a.max.y() - 1e-9;
}

}  // namespace

TEST(Furniture, ParsesTheFixtureCatalogue) {
  const auto entries = read_sh3f_catalogue(kFixtureDir / "fixture.sh3f");
  ASSERT_EQ(entries.size(), 4u);  // the entry without a model is skipped
  EXPECT_EQ(entries[0].id, kBed);
  EXPECT_EQ(entries[0].name, "Fixture bed");
  EXPECT_EQ(entries[0].category, "Bedroom");
  EXPECT_EQ(entries[0].model, "fixture/bed/bed.obj");
  EXPECT_DOUBLE_EQ(entries[0].width, 1.40);
  EXPECT_DOUBLE_EQ(entries[0].depth, 2.00);
  EXPECT_DOUBLE_EQ(entries[0].height, 0.60);
  EXPECT_EQ(entries[0].creator, "toponav tests");
  EXPECT_EQ(entries[0].license, "Public domain");
  EXPECT_EQ(entries[0].catalogue, "fixture.sh3f");
  EXPECT_EQ(entries[1].name, "Fixture toilet \xc3\xa9");  // \u00e9 as UTF-8
  EXPECT_EQ(entries[1].category, "Bathroom");             // a continued line
  EXPECT_TRUE(entries[2].model_rotation.isIdentity());
  EXPECT_THROW(parse_catalogue_properties("model#1=/a.obj\nwidth#1=wide\ndepth#1=1\nheight#1=1\n", "bad.sh3f"), Error);
  EXPECT_THROW(read_sh3f_catalogue(kFixtureDir / "missing.sh3f"), Error);
}

TEST(Furniture, CacheBytesAreDeterministic) {
  const fs::path a = scratch("cache_a"), b = scratch("cache_b");
  const FurnitureCacheIndex ia = build_furniture_cache(fixture_config(a));
  build_furniture_cache(fixture_config(b));
  ASSERT_EQ(ia.models.size(), 4u);
  EXPECT_EQ(ia.missing.size(), toponav::test::shipped_furniture_table().model_ids().size() - 4);
  const auto ta = tree(a), tb = tree(b);
  EXPECT_GE(ta.size(), 6u);  // index, four models, one texture
  EXPECT_TRUE(ta == tb);
  // the key folder is found again, and a different limit gets another folder
  EXPECT_EQ(furniture_cache_dir(fixture_config(a)), ia.dir);
  FurnitureCacheConfig other = fixture_config(a);
  other.max_triangles = 100;
  EXPECT_NE(furniture_cache_dir(other), ia.dir);
}

TEST(Furniture, ModelsAreNormalisedAndTexturesResolve) {
  const FurnitureLibrary& lib = fixture_library();
  ASSERT_EQ(lib.num_models(), 4u);
  for (const char* id : {kBed, kToilet, kFridge, kCot}) {
    const FurnitureModel* m = lib.find(id);
    ASSERT_NE(m, nullptr) << id;
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (const auto& v : m->vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    EXPECT_LT((lo - Eigen::Vector3f(-0.5f, -0.5f, 0.0f)).norm(), 1e-5f) << id;
    EXPECT_LT((hi - Eigen::Vector3f(0.5f, 0.5f, 1.0f)).norm(), 1e-5f) << id;
    EXPECT_EQ(m->uvs.size(), m->vertices.size());
  }
  // front faces +y: the bed's headboard (its top) is at the back, the fridge's handle in front
  const FurnitureModel& bed = *lib.find(kBed);
  for (size_t v = 0; v < bed.vertices.size(); ++v) {
    if (bed.vertices[v].z() > 0.99f) {
      EXPECT_LT(bed.vertices[v].y(), -0.4f);
    }
  }
  const FurnitureModel& fridge = *lib.find(kFridge);
  for (const Material& mat : fridge.materials) EXPECT_EQ(mat.name.find("glass"), std::string::npos) << "glass dropped";
  EXPECT_DOUBLE_EQ(fridge.width, 0.70);
  EXPECT_DOUBLE_EQ(fridge.height, 1.80);
  // the cover's texture: a key into the cache, decoded by the texture store
  std::string key;
  for (const Material& mat : bed.materials)
    if (!mat.texture.empty()) key = mat.texture;
  ASSERT_EQ(key.rfind("furniture/", 0), 0u) << key;
  TextureStore store(kLibraryCache);
  const TextureImage* img = store.find(key);
  ASSERT_NE(img, nullptr);
  EXPECT_EQ(img->width, 8);
  EXPECT_EQ(img->height, 8);
  EXPECT_EQ(img->pixel(1, 0)[0], 65);  // the fixture's pixel (x=1, y=0) is (65, 90, 200)
  EXPECT_EQ(img->pixel(1, 0)[2], 200);
  EXPECT_EQ(store.find(key), img);      // loaded once
  EXPECT_EQ(store.find("furniture/none.png"), nullptr);
}

TEST(Furniture, DecimationStaysWithinTheBound) {
  FurnitureModel grid = grid_model(120);  // 28,800 triangles
  decimate(grid, 1500);
  EXPECT_LE(grid.triangles.size(), 1500u);
  EXPECT_GE(grid.triangles.size(), 500u);
  EXPECT_EQ(grid.uvs.size(), grid.vertices.size());
  std::set<int> mats(grid.tri_material.begin(), grid.tri_material.end());
  EXPECT_EQ(mats, (std::set<int>{0, 1}));  // both materials survive
  for (size_t v = 0; v < grid.vertices.size(); ++v)  // UVs still follow the positions
    EXPECT_NEAR(grid.uvs[v].x(), grid.vertices[v].x() + 0.5f, 1e-4f);
  FurnitureModel soup = soup_model(2000);  // 24,000 triangles in 2,000 parts
  decimate(soup, 1500);
  EXPECT_LE(soup.triangles.size(), 1500u);
  EXPECT_GT(soup.triangles.size(), 0u);
  for (const auto& t : soup.triangles)
    for (uint32_t k : t) EXPECT_LT(k, soup.vertices.size());
  FurnitureModel small = grid_model(4);  // under the bound: untouched
  decimate(small, 1500);
  EXPECT_EQ(small.triangles.size(), 32u);
}

TEST(Furniture, ObjectBoxesAreTheCatalogueSizes) {
  const Building& b = fixture_building();
  const FurnitureLibrary& lib = fixture_library();
  int drawn = 0;
  for (const Object& o : b.objects) {
    if (o.models.size() != 1) continue;
    const FurnitureModel* m = lib.find(o.models[0]);
    ASSERT_NE(m, nullptr);
    ++drawn;
    const Eigen::Vector3d s = o.box.size();
    const bool turned = std::abs(std::sin(o.heading)) > 0.5;  // facing ±x: width runs along y
    EXPECT_NEAR(turned ? s.y() : s.x(), m->width, 1e-9) << o.cls;
    EXPECT_NEAR(turned ? s.x() : s.y(), m->depth, 1e-9) << o.cls;
    EXPECT_NEAR(s.z(), m->height, 1e-9) << o.cls;
    // the instance's geometry fills exactly that box
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (size_t t = 0; t < b.mesh->num_triangles(); ++t)
      if (b.mesh->tri_object[t] == o.id)
        for (uint32_t v : b.mesh->triangles[t]) lo = lo.cwiseMin(b.mesh->vertices[v]), hi = hi.cwiseMax(b.mesh->vertices[v]);
    EXPECT_LT((lo.cast<double>() - o.box.min).norm(), 1e-4) << o.cls;
    EXPECT_LT((hi.cast<double>() - o.box.max).norm(), 1e-4) << o.cls;
  }
  EXPECT_GT(drawn, 0);
  EXPECT_FALSE(b.mesh->instances.empty());
  EXPECT_LE(b.mesh->models.size(), 4u);  // one copy per model, however many instances
}

TEST(Furniture, WallPiecesFaceTheRoom) {
  const Building& b = fixture_building();
  for (const Object& o : b.objects) {
    if (o.cls != "bed" && o.cls != "toilet" && o.cls != "fridge") continue;
    const Region* r = b.find_region(o.region);
    ASSERT_NE(r, nullptr);
    // its back (opposite the heading) touches a wall of the room's interior
    const Eigen::Vector2d front(std::sin(o.heading), std::cos(o.heading));
    const Eigen::Vector2d c = o.box.center().head<2>(), half = 0.5 * o.box.size().head<2>();
    const Eigen::Vector2d back = c - Eigen::Vector2d(front.x() * half.x(), front.y() * half.y());
    const double gap = std::min({std::abs(back.x() - r->box.min.x()), std::abs(back.x() - r->box.max.x()),
                                 std::abs(back.y() - r->box.min.y()), std::abs(back.y() - r->box.max.y())});
    EXPECT_LT(gap, 1e-6) << o.cls << " heading " << o.heading;
  }
}

TEST(Furniture, NoOverlapsAndEveryRoomHasItsMinimumSet) {
  const FurnitureLibrary& lib = fixture_library();
  const FurnitureTable& table = lib.table();
  std::set<char> codes;
  for (int k = 0; k < 6; ++k) {
    const Building b = k == 1 ? fixture_building() : generate_building("val", 9, k, lib);
    for (const Region& r : b.regions) {
      codes.insert(r.code);
      for (const auto& group : table.room(r.code).minimum) {
        bool found = false;
        for (const Object& o : b.objects)
          found = found || (o.region == r.index && std::count(group.begin(), group.end(), o.cls));
        EXPECT_TRUE(found) << b.id << " region " << r.index << " (" << r.code << ") lacks a " << group.front();
      }
    }
    for (size_t i = 0; i < b.objects.size(); ++i)
      for (size_t j = i + 1; j < b.objects.size(); ++j) {
        const Object &p = b.objects[i], &q = b.objects[j];
        EXPECT_FALSE(p.region == q.region && overlap(p.box, q.box)) << p.cls << " / " << q.cls;
      }
    for (const Object& o : b.objects) {  // the fixture's classes are drawn with their model
      const bool fixture_class = o.cls == "bed" || o.cls == "toilet" || o.cls == "fridge";
      EXPECT_TRUE(!fixture_class || o.models.size() == 1u) << o.cls;
    }
  }
  for (char c : {'a', 'b', 'k'}) EXPECT_TRUE(codes.count(c)) << c;
  // the minimum sets of the issue: a bedroom has a bed, a kitchen counters and a stove or a
  // fridge, a bathroom a toilet or a tub or a sink
  using Groups = std::vector<std::vector<std::string>>;
  EXPECT_EQ(table.room('b').minimum, (Groups{{"bed"}}));
  EXPECT_EQ(table.room('k').minimum, (Groups{{"counter"}, {"stove", "fridge"}}));
  EXPECT_EQ(table.room('a').minimum, (Groups{{"toilet", "sink", "bathtub"}}));
}

TEST(Furniture, BoxesWithoutACatalogue) {
  const FurnitureLibrary boxes(toponav::test::shipped_furniture_table());
  const Building b = generate_building("train", 4, 1, boxes);
  EXPECT_FALSE(b.objects.empty());
  EXPECT_TRUE(b.mesh->instances.empty());
  for (const Object& o : b.objects) {
    EXPECT_TRUE(o.models.empty());
    const FurnitureClass& c = boxes.table().get_class(o.cls);
    const Eigen::Vector3d s = o.box.size();
    EXPECT_NEAR(s.z(), c.box.z(), 1e-9) << o.cls;
    // the class's box, or (a must-have in a cramped room) the same shrunk to 70 % or 50 %
    const double ratio = std::max(s.x(), s.y()) / std::max(c.box.x(), c.box.y());
    EXPECT_TRUE(std::abs(ratio - 1.0) < 1e-9 || std::abs(ratio - 0.7) < 1e-9 || std::abs(ratio - 0.5) < 1e-9) << o.cls;
  }
}

TEST(Furniture, InstancedRaysMatchTheFlatReference) {
  const TriangleMesh& mesh = *fixture_building().mesh;
  ASSERT_FALSE(mesh.instances.empty());
  const RayScene inst(mesh), flat(mesh, false, Instancing::kFlat);
  EXPECT_LT(inst.traced_triangles(), flat.traced_triangles());
  Rng rng(11);
  int rays = 0, furniture_hits = 0, mismatches = 0;
  for (const Viewpoint& vp : fixture_building().nav.viewpoints) {
    const Eigen::Vector3f o = vp.position.cast<float>();
    for (int k = 0; k < 64; ++k) {
      const Eigen::Vector3f d = Eigen::Vector3f(static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-1, 1)),
                                                static_cast<float>(rng.uniform(-1, 0.2))).normalized();
      const auto a = inst.intersect(o, d), b = flat.intersect(o, d);
      ++rays;
      ASSERT_EQ(a.has_value(), b.has_value());
      if (!a) continue;
      const bool same = a->triangle == b->triangle && std::abs(a->t - b->t) <= 1e-4f * std::max(1.0f, b->t) &&
                        std::abs(std::abs(a->normal.dot(b->normal)) - 1.0f) < 1e-3f &&
                        std::abs(a->u - b->u) < 1e-3f && std::abs(a->v - b->v) < 1e-3f;
      mismatches += !same;
      if (mesh.tri_object[b->triangle] >= 0) {
        ++furniture_hits;
        EXPECT_EQ(a->instance, mesh.instance_of(static_cast<size_t>(b->triangle)));
      }
      EXPECT_EQ(b->instance, -1);  // the flat scene knows no instances
      // the occlusion query agrees too
      const Eigen::Vector3f end = o + 0.999f * b->t * d, past = o + 1.01f * b->t * d;
      EXPECT_EQ(inst.occluded(o, end), flat.occluded(o, end));
      EXPECT_TRUE(inst.occluded(o, past));
    }
  }
  EXPECT_GT(furniture_hits, 20);
  // rays through a shared edge may pick either triangle: a tiny share
  EXPECT_LE(mismatches, rays / 500) << mismatches << " of " << rays;
  // the packet query reports the same triangles and barycentrics
  alignas(64) int valid[16];
  alignas(64) float ox[16], oy[16], oz[16], dx[16], dy[16], dz[16], t[16], nx[16], ny[16], nz[16], bu[16], bv[16];
  alignas(64) int tri[16];
  const Eigen::Vector3f o = fixture_building().nav.viewpoints[0].position.cast<float>();
  for (int i = 0; i < 16; ++i) {
    const Eigen::Vector3f d = Eigen::Vector3f(std::cos(0.4f * i), std::sin(0.4f * i), -0.3f).normalized();
    valid[i] = 1;
    ox[i] = o.x(), oy[i] = o.y(), oz[i] = o.z(), dx[i] = d.x(), dy[i] = d.y(), dz[i] = d.z();
  }
  inst.intersect16(valid, ox, oy, oz, dx, dy, dz, t, tri, nx, ny, nz, bu, bv);
  for (int i = 0; i < 16; ++i) {
    const auto ref = flat.intersect(o, Eigen::Vector3f(dx[i], dy[i], dz[i]));
    ASSERT_TRUE(ref.has_value());
    EXPECT_EQ(tri[i], ref->triangle);
    EXPECT_NEAR(t[i], ref->t, 1e-4f * ref->t);
    EXPECT_NEAR(bu[i], ref->u, 1e-3f);
  }
}

TEST(Furniture, GlbRoundTripKeepsInstancesUvsAndTextures) {
  TriangleMesh a = *fixture_building().mesh;
  a.materials[static_cast<size_t>(a.tri_material[0])].pattern = 3;  // persisted too
  const fs::path file = scratch("glb") / "mesh.glb";
  write_mesh_glb(a, file);
  const TriangleMesh b = read_mesh_glb(file);
  ASSERT_EQ(b.num_triangles(), a.num_triangles());
  ASSERT_EQ(b.instances.size(), a.instances.size());
  ASSERT_EQ(b.models.size(), a.models.size());
  EXPECT_EQ(b.uvs.size(), b.vertices.size());
  for (size_t k = 0; k < a.instances.size(); ++k) {
    const MeshInstance &ia = a.instances[k], &ib = b.instances[k];
    EXPECT_EQ(ib.region, ia.region);
    EXPECT_EQ(ib.object, ia.object);
    EXPECT_EQ(ib.flags, ia.flags);
    EXPECT_EQ(b.models[ib.model].name, a.models[ia.model].name);
    EXPECT_EQ(b.models[ib.model].triangles.size(), a.models[ia.model].triangles.size());
    EXPECT_LT((ib.world_T_model.matrix() - ia.world_T_model.matrix()).cwiseAbs().maxCoeff(), 1e-5f);
  }
  // each model keeps its vertices with their UVs (as a set: the file groups triangles by material)
  for (const MeshModel& ma : a.models) {
    const MeshModel* mb = nullptr;
    for (const MeshModel& m : b.models) if (m.name == ma.name) mb = &m;
    ASSERT_NE(mb, nullptr);
    auto corners = [](const MeshModel& m) {
      std::multiset<std::array<int, 5>> out;
      for (const auto& t : m.triangles)
        for (uint32_t v : t)
          out.insert({static_cast<int>(std::lround(m.vertices[v].x() * 1e4)), static_cast<int>(std::lround(m.vertices[v].y() * 1e4)),
                      static_cast<int>(std::lround(m.vertices[v].z() * 1e4)), static_cast<int>(std::lround(m.uvs[v].x() * 1e4)),
                      static_cast<int>(std::lround(m.uvs[v].y() * 1e4))});
      return out;
    };
    EXPECT_TRUE(corners(ma) == corners(*mb)) << ma.name;
  }
  // materials: texture keys and patterns survive
  std::map<std::string, Material> mb;
  for (const Material& m : b.materials) mb[m.name] = m;
  int textured = 0;
  const std::set<int> used(a.tri_material.begin(), a.tri_material.end());  // glTF keeps used ones
  for (int i : used) {
    const Material& m = a.materials[static_cast<size_t>(i)];
    ASSERT_TRUE(mb.count(m.name)) << m.name;
    EXPECT_EQ(mb[m.name].texture, m.texture) << m.name;
    EXPECT_EQ(mb[m.name].pattern, m.pattern) << m.name;
    EXPECT_LT((mb[m.name].albedo - m.albedo).norm(), 1e-6f) << m.name;
    textured += !m.texture.empty();
  }
  EXPECT_GT(textured, 0);
  // the same rays hit the same surfaces in the reloaded mesh
  const RayScene sa(a), sb(b);
  for (const Viewpoint& vp : fixture_building().nav.viewpoints) {
    const Eigen::Vector3f o = vp.position.cast<float>(), d(0.6f, 0.3f, -0.5f);
    const auto ha = sa.intersect(o, d.normalized()), hb = sb.intersect(o, d.normalized());
    ASSERT_EQ(ha.has_value(), hb.has_value());
    if (!ha) continue;
    EXPECT_NEAR(ha->t, hb->t, 1e-4f);
    EXPECT_EQ(a.tri_object[ha->triangle], b.tri_object[hb->triangle]);
    EXPECT_EQ(a.tri_region[ha->triangle], b.tri_region[hb->triangle]);
    EXPECT_EQ(a.instance_of(ha->triangle) >= 0, b.instance_of(hb->triangle) >= 0);
  }
}

TEST(Furniture, InstancesAppendFlatTriangles) {
  TriangleMesh m;
  m.add_box({{0, 0, 0}, {1, 1, 1}}, 0, -1, m.material("wall", {0.5f, 0.5f, 0.5f}));
  MeshModel model;
  model.name = "tri";
  model.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  model.uvs = {{0, 0}, {1, 0}, {0, 1}};
  model.triangles = {{0, 1, 2}};
  model.tri_material = {0};
  m.models.push_back(model);
  const Eigen::Affine3f T = Eigen::Translation3f(5, 0, 0) * Eigen::Scaling(2.0f);
  EXPECT_EQ(m.add_instance(0, T, 3, 7), 0);
  EXPECT_EQ(m.add_instance(0, Eigen::Affine3f::Identity(), 3, 8), 1);
  ASSERT_EQ(m.num_triangles(), 14u);
  EXPECT_EQ(m.uvs.size(), m.vertices.size());
  EXPECT_EQ(m.tri_object[12], 7);
  EXPECT_EQ(m.tri_region[13], 3);
  EXPECT_TRUE(m.vertices[m.triangles[12][1]].isApprox(Eigen::Vector3f(7, 0, 0)));
  EXPECT_TRUE(m.uvs[m.triangles[12][2]].isApprox(Eigen::Vector2f(0, 1)));
  EXPECT_EQ(m.instance_of(0), -1);
  EXPECT_EQ(m.instance_of(12), 0);
  EXPECT_EQ(m.instance_of(13), 1);
  EXPECT_EQ(m.find_model("tri"), 0);
  EXPECT_EQ(m.find_model("none"), -1);
}

TEST(Furniture, LibraryWithoutCatalogueNamesTheFolderAndThePackage) {
  FurnitureConfig c = toponav::test::fixture_furniture_config();
  c.catalogue = fs::path(TOPONAV_TEST_OUTPUT) / "furniture" / "no_such_catalogue";
  try {
    FurnitureLibrary::load(c);
    FAIL() << "loaded a library without a catalogue";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(c.catalogue.string()), std::string::npos) << what;
    EXPECT_NE(what.find("sweethome3d-furniture"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}
