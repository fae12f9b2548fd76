// docs/reliability.md's rows on building.json, connectivity.json, vp2room labels, meshes, `import-mp3d` and `import-mesh`.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/app/cli_run.h"
#include "tests/app/reliability/fixture.h"

namespace toponav::test::reliability {

std::vector<Row> building_rows() {
  const Fixture& f = fixture();
  const std::string vp = f.viewpoint, b = s(f.building);
  return {
      {"a building folder that does not exist", "{D}/none: not a building directory",
       [=](const fs::path& D) { return "info " + s(D / "none"); }},
      {"building.json truncated", "building.json: malformed JSON",
       [=](const fs::path& D) {
         const fs::path c = f.copy_building(D);
         const std::string t = read(c / "building.json");
         write(c / "building.json", t.substr(0, t.size() / 2));
         return "info " + s(c);
       }},
      {"building.json: a field of the wrong type", "building.json",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) {
           j["version"] = "two";
         });
       }},
      {"building.json: an unknown region code", "unknown region code",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) {
           j["regions"][0]["code"] = "#";
         });
       }},
      {"the building's mesh missing", "mesh.glb",
       [=](const fs::path& D) {
         const fs::path c = f.copy_building(D);
         fs::remove(c / "mesh.glb");
         return "pano " + s(c) + " --viewpoint " + vp + " --out " + s(D / "out" / "p.png");
       }},
      {"connectivity.json: a pose with x = 1e39 (overflows float)", "connectivity.json",
       [=](const fs::path& D) {
         return f.info_with(D, "connectivity.json", [](json& j) {
           j[0]["pose"][3] = 1e39;
         });
       }},
      {"connectivity.json: a pose of sixteen 1e308s (not rigid)", "not a rigid transform",
       [=](const fs::path& D) {
         return f.info_with(D, "connectivity.json", [](json& j) {
           j[0]["pose"] = json(std::vector<double>(16, 1e308));
         });
       }},
      {"connectivity.json: a duplicate image_id", "connectivity.json",
       [=](const fs::path& D) {
         return f.info_with(D, "connectivity.json", [](json& j) {
           j[1]["image_id"] = j[0]["image_id"];
         });
       }},
      {"connectivity.json: a one-way edge", "(edges go both ways)",
       [=](const fs::path& D) {
         return f.info_with(D, "connectivity.json", [](json& j) {
           for (size_t k = 1; k < j.size(); ++k)
             if (j[0]["unobstructed"][k].get<bool>()) {
               j[0]["unobstructed"][k] = false;  // entry k still says true
               break;
             }
         });
       }},
      {"`import-mp3d`: a connectivity file that is not JSON", "_connectivity.json: malformed JSON",
       [=](const fs::path& D) {
         const std::string scan = f.building.filename().string();
         write(D / "conn" / (scan + "_connectivity.json"), "{\"image_id\": ");
         fs::copy_file(f.building / "vp2room_label.json", D / "labels.json");
         return "import-mp3d --connectivity " + s(D / "conn") + " --labels " + s(D / "labels.json") + " --out " + s(D / "out");
       }},
      {"`import-mp3d`: labels of the wrong shape", "labels.json",
       [=](const fs::path& D) {
         const std::string scan = f.building.filename().string();
         fs::create_directories(D / "conn");
         fs::copy_file(f.building / "connectivity.json", D / "conn" / (scan + "_connectivity.json"));
         write(D / "labels.json", R"({"label_info": 3, "pano_info": []})");
         return "import-mp3d --connectivity " + s(D / "conn") + " --labels " + s(D / "labels.json") + " --out " + s(D / "out");
       }},
      {"`import-mesh`: a region box of ±1e308", "regions.json: region 0 ('living room'): min lies beyond 1e6 m",
       [=](const fs::path& D) {
         json j = json::parse(read(fs::path(TOPONAV_SOURCE_DIR) / "resources/samples/house_regions.json"));
         j["regions"][0]["min"] = {-1e308, -1e308, -1e308};
         j["regions"][0]["max"] = {1e308, 1e308, 1e308};
         write(D / "regions.json", j.dump());
         return "import-mesh " + s(fs::path(TOPONAV_SOURCE_DIR) / "resources/samples/house.glb") + " --regions " + s(D / "regions.json") +
                " --out " + s(D / "out");
       }},
      {"`import-mesh`: a mesh file that is not a mesh", "m.glb",
       [=](const fs::path& D) {
         write(D / "m.glb", "glTF? no");
         return "import-mesh " + s(D / "m.glb") + " --regions " + s(fs::path(TOPONAV_SOURCE_DIR) / "resources/samples/house_regions.json") +
                " --out " + s(D / "out");
       }},
      {"`import-mesh`: a mesh with a vertex at 1e20 (imported; `pano` then aborted inside Embree)", "far.obj: a vertex (1e+20, 1e+20, 1e+20) lies beyond 1e6 m",
       [=](const fs::path& D) {
         // a 6 m room, and one far triangle
         write(D / "far.obj",
               "v 0 0 0\nv 6 0 0\nv 6 6 0\nv 0 6 0\nv 0 0 2.7\nv 0 6 2.7\nv 6 6 2.7\nv 6 0 2.7\n"
               "v 1e20 1e20 1e20\nv 1e20 1.1e20 1e20\nv 1e20 1e20 1.1e20\n"
               "f 1 2 3\nf 1 3 4\nf 5 6 7\nf 5 7 8\nf 1 5 8\nf 1 8 2\nf 4 3 7\nf 4 7 6\nf 1 4 6\nf 1 6 5\nf 2 8 7\nf 2 7 3\nf 9 10 11\n");
         write(D / "r.json", R"({"version": 1, "up": "z", "regions": [{"name": "living", "code": "l", "min": [0.1, 0.1, -0.1], "max": [5.9, 5.9, 2.6]}]})");
         return "import-mesh " + s(D / "far.obj") + " --regions " + s(D / "r.json") + " --out " + s(D / "out");
       }},
      {"vp2room: a viewpoint in region 999, which building.json lacks (a phantom room)", "is not a region of building.json",
       [=](const fs::path& D) {
         return f.info_with(D, "vp2room_label.json", [](json& j) {
           json& panos = j["pano_info"].begin().value();
           panos.begin().value()["region_index"] = "999";
         });
       }},
      {"building.json: camera_height 1e300", "camera_height",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) {
           j["camera_height"] = 1e300;
         });
       }},
      {"building.json: a floor whose ceiling is below its floor", "z_ceiling must lie above z_floor",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) {
           j["floors"][0]["z_ceiling"] = -1.0;
         });
       }},
      {"building.json: a region on a floor 'floors' does not list", "which 'floors' does not list",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) {
           j["regions"][0]["floor"] = 99;
         });
       }},
      // found by the same sweep, fixed in session 29
      {"building.json: a negative floor index", "floor index -2 is negative (floors count from 0)",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) { j["floors"][0]["index"] = -2; });
       }},
      {"building.json: a floor listed twice", "floor 0 is listed twice",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) { j["floors"].push_back(j["floors"][0]); });
       }},
      {"connectivity.json a FIFO (the reader waited for a writer forever)", "connectivity.json: is a FIFO, not a JSON file",
       [=](const fs::path& D) {
         const fs::path c = f.copy_building(D);
         fs::remove(c / "connectivity.json");
         EXPECT_EQ(::mkfifo((c / "connectivity.json").c_str(), 0666), 0);
         return "info " + s(c);
       }},
      {"`info` of a folder of buildings (\"connectivity.json: cannot open\")", "is a folder of buildings, not a building; give one of them",
       [=](const fs::path&) { return "info " + s(f.buildings); }},
      {"`import-mp3d --scans` listing \"# comment\" (the error came after a progress line)", "\"# comment\" is not a scan id",
       [=](const fs::path& D) {
         write(D / "scans.txt", "# comment\n");
         return "import-mp3d --connectivity " + s(D) + " --labels " + s(f.building / "vp2room_label.json") + " --scans " +
                s(D / "scans.txt") + " --out " + s(D / "out");
       }},
      {"building.json: an object box of 1e308", "box corner beyond 1e6 m",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) { j["objects"][0]["max"] = {1e308, 1e308, 1e308}; });
       }},
      {"building.json: two objects with one id (an episode's objId picked either)", "is listed twice (object ids are unique)",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) { j["objects"][1]["id"] = j["objects"][0]["id"]; });
       }},
      {"building.json: an object of class \"\"", "has an empty class",
       [=](const fs::path& D) {
         return f.info_with(D, "building.json", [](json& j) { j["objects"][0]["class"] = ""; });
       }},
      {"vp2room_label.json: a label that contradicts its region's code", "is not region",
       [=](const fs::path& D) {
         return f.info_with(D, "vp2room_label.json", [](json& j) {
           for (auto& [scan, panos] : j["pano_info"].items())
             for (auto& [vp, e] : panos.items()) {
               e["region_label"] = e["region_label"] == "k" ? "b" : "k";
               return;
             }
         });
       }},
      {"connectivity.json: a height of \"x\" (ignored)", "height is not a number of metres in [0, 100]",
       [=](const fs::path& D) {
         return f.info_with(D, "connectivity.json", [](json& j) { j[0]["height"] = "x"; });
       }},
  };
}

}  // namespace toponav::test::reliability
