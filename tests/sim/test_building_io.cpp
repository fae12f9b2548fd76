// Building directories: round trip and one-line errors naming the file, with no half-written output.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/json_file.h"
#include "sim/procgen/generator.h"
#include "tests/sim/furniture_fixture.h"

using namespace toponav::sim;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "building_io" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

const Building& sample() {
  static const Building b = generate_building("val", 2, 0, toponav::test::fixture_furniture());
  return b;
}

fs::path written(const std::string& name) {
  const fs::path dir = scratch(name) / sample().id;
  write_building(sample(), dir);
  return dir;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

nlohmann::json read(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::string load_error(const fs::path& dir) {
  try {
    load_building(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(BuildingIo, RoundTrip) {
  const fs::path dir = written("roundtrip");
  const Building b = load_building(dir);
  const Building& a = sample();
  EXPECT_EQ(b.id, a.id);
  ASSERT_EQ(b.nav.size(), a.nav.size());
  for (int i = 0; i < a.nav.size(); ++i) {
    EXPECT_EQ(b.nav.viewpoints[i].id, a.nav.viewpoints[i].id);
    EXPECT_EQ(b.nav.viewpoints[i].region_index, a.nav.viewpoints[i].region_index);
    EXPECT_EQ(b.nav.viewpoints[i].region_code, a.nav.viewpoints[i].region_code);
    EXPECT_LT((b.nav.viewpoints[i].position - a.nav.viewpoints[i].position).norm(), 1e-4);
    EXPECT_EQ(b.nav.unobstructed[i], a.nav.unobstructed[i]);
    EXPECT_EQ(b.nav.visible[i], a.nav.visible[i]);
  }
  ASSERT_EQ(b.regions.size(), a.regions.size());
  ASSERT_EQ(b.objects.size(), a.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(b.objects[i].cls, a.objects[i].cls);
    EXPECT_EQ(b.objects[i].region, a.objects[i].region);
  }
  ASSERT_TRUE(b.has_geometry());
  EXPECT_EQ(b.mesh->num_triangles(), a.mesh->num_triangles());
  // per-triangle labels survive glTF: the multiset of (region, object) per triangle matches
  std::map<std::pair<int, int>, int> ca, cb;
  for (size_t t = 0; t < a.mesh->num_triangles(); ++t) ca[{a.mesh->tri_region[t], a.mesh->tri_object[t]}]++;
  for (size_t t = 0; t < b.mesh->num_triangles(); ++t) cb[{b.mesh->tri_region[t], b.mesh->tri_object[t]}]++;
  EXPECT_EQ(ca, cb);
  // z-up survives glTF's y-up: the mesh's bounding box is the same
  Eigen::Vector3f amin = Eigen::Vector3f::Constant(1e9), bmin = amin;
  for (const auto& v : a.mesh->vertices) amin = amin.cwiseMin(v);
  for (const auto& v : b.mesh->vertices) bmin = bmin.cwiseMin(v);
  EXPECT_LT((amin - bmin).norm(), 1e-4);
}

TEST(BuildingIo, FilesFollowTheConventions) {
  const fs::path dir = written("conventions");
  const auto conn = read(dir / "connectivity.json");
  ASSERT_TRUE(conn.is_array());
  const size_t n = conn.size();
  for (const auto& e : conn) {
    ASSERT_TRUE(e["image_id"].is_string());
    ASSERT_EQ(e["pose"].size(), 16u);
    ASSERT_EQ(e["unobstructed"].size(), n);
    ASSERT_EQ(e["visible"].size(), n);
    ASSERT_TRUE(e["included"].is_boolean());
    ASSERT_TRUE(e["height"].is_number());
  }
  const auto labels = read(dir / "vp2room_label.json");
  const auto& panos = labels["pano_info"][sample().id];
  EXPECT_EQ(panos.size(), n);
  for (const auto& [id, p] : panos.items()) {
    ASSERT_TRUE(p["region_index"].is_string());
    ASSERT_TRUE(p["region_label"].is_string());
    ASSERT_EQ(p["position"].size(), 3u);
    for (const auto& x : p["position"]) ASSERT_TRUE(x.is_string());
  }
  EXPECT_EQ(read(dir / "building.json")["version"], kBuildingJsonVersion);
}

TEST(BuildingIo, MalformedJsonNamesFile) {
  const fs::path dir = written("malformed");
  write_file(dir / "connectivity.json", "[{\"image_id\": \"a\", ");
  const std::string e = load_error(dir);
  EXPECT_NE(e.find((dir / "connectivity.json").string()), std::string::npos) << e;
  EXPECT_NE(e.find("malformed JSON"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one line";
}

TEST(BuildingIo, MissingMesh) {
  const fs::path dir = written("nomesh");
  fs::remove(dir / "mesh.glb");
  const std::string e = load_error(dir);
  EXPECT_NE(e.find("mesh.glb"), std::string::npos) << e;
  EXPECT_NE(e.find("missing mesh"), std::string::npos) << e;
}

TEST(BuildingIo, DanglingViewpointId) {
  const fs::path dir = written("dangling");
  auto labels = read(dir / "vp2room_label.json");
  labels["pano_info"][sample().id]["not_a_viewpoint"] = {{"region_index", "0"}, {"region_label", "k"}};
  write_file(dir / "vp2room_label.json", labels.dump());
  const std::string e = load_error(dir);
  EXPECT_NE(e.find("vp2room_label.json"), std::string::npos) << e;
  EXPECT_NE(e.find("not_a_viewpoint: dangling viewpoint id"), std::string::npos) << e;
}

TEST(BuildingIo, WrongVersion) {
  const fs::path dir = written("version");
  auto bj = read(dir / "building.json");
  bj["version"] = 99;
  write_file(dir / "building.json", bj.dump());
  const std::string e = load_error(dir);
  EXPECT_NE(e.find("building.json"), std::string::npos) << e;
  EXPECT_NE(e.find("unsupported version 99"), std::string::npos) << e;
}

TEST(BuildingIo, UnknownRegionCode) {
  const fs::path dir = written("code");
  auto labels = read(dir / "vp2room_label.json");
  auto& panos = labels["pano_info"][sample().id];
  panos.begin().value()["region_label"] = "Q";
  write_file(dir / "vp2room_label.json", labels.dump());
  const std::string e = load_error(dir);
  EXPECT_NE(e.find("unknown region code \"Q\""), std::string::npos) << e;
}

TEST(BuildingIo, MatrixOfWrongLength) {
  const fs::path dir = written("matrix");
  auto conn = read(dir / "connectivity.json");
  conn[0]["unobstructed"].erase(0);
  write_file(dir / "connectivity.json", conn.dump());
  const std::string e = load_error(dir);
  EXPECT_NE(e.find("unobstructed must be a boolean array of length"), std::string::npos) << e;
}

TEST(BuildingIo, FailedWriteLeavesExistingBuildingIntact) {
  const fs::path dir = written("atomic");
  const auto before = fs::file_size(dir / "connectivity.json");
  Building broken = sample();
  broken.mesh->materials.clear();
  broken.mesh->tri_material.assign(broken.mesh->num_triangles(), 12345);  // exporter must fail
  EXPECT_ANY_THROW(write_building(broken, dir));
  EXPECT_EQ(fs::file_size(dir / "connectivity.json"), before);
  EXPECT_NO_THROW(load_building(dir));
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(e.path(), dir) << "no temp folder left behind";
}

TEST(BuildingIo, ListsBuildingFoldersSortedAndNeverALeftoverStagingFolder) {
  const fs::path root = scratch("list");
  for (const char* id : {"b_2", "b_1"}) {
    fs::create_directories(root / id);
    write_file(root / id / "connectivity.json", "[]");
  }
  // An interrupted write leaves a staging folder that looks like a building: never listed.
  const fs::path staging = toponav::make_temp_dir_beside(root / "b_3");
  write_file(staging / "connectivity.json", "[]");
  fs::create_directories(root / ".b_0.tmp123");  // an older build's staging name
  write_file(root / ".b_0.tmp123" / "connectivity.json", "[]");
  fs::create_directories(root / "notes");  // not a building: no connectivity.json
  write_file(root / "README.txt", "mine");
  EXPECT_EQ(list_building_folders(root), (std::vector<fs::path>{root / "b_1", root / "b_2"}));
}

TEST(BuildingIo, ListingErrorsAreOneLineNamingTheFolder) {
  const fs::path root = scratch("list_errors");
  fs::create_directories(root / "empty");
  const auto error_of = [](const fs::path& dir) {
    try {
      list_building_folders(dir);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of(root / "missing"), (root / "missing").string() + ": not a folder of buildings");
  EXPECT_EQ(error_of(root / "empty"), (root / "empty").string() + ": holds no building folders");
}

TEST(JsonFile, AnArrayWrittenElementByElementHasTheBytesOfTheWholeTree) {
  const fs::path dir = fs::path(TOPONAV_TEST_OUTPUT) / "json_array";
  fs::create_directories(dir);
  const std::vector<nlohmann::json> arrays = {
      nlohmann::json::array(),
      nlohmann::json::array({1}),
      nlohmann::json::parse(R"([{"a": [1, [2.5, "x\ny"], {}], "b": {"c": null, "d": []}}, "two\n lines", 3e-310, [], {"é": true}])"),
  };
  for (size_t k = 0; k < arrays.size(); ++k) {
    const nlohmann::json& arr = arrays[k];
    write_json_atomically(dir / "tree.json", arr);
    write_json_array_atomically(dir / "stream.json", arr.size(), [&](size_t i) { return arr[i]; });
    std::ifstream a(dir / "tree.json", std::ios::binary), b(dir / "stream.json", std::ios::binary);
    const std::string ta{std::istreambuf_iterator<char>(a), {}}, tb{std::istreambuf_iterator<char>(b), {}};
    EXPECT_EQ(ta, tb) << "array " << k;
  }
}
