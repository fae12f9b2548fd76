// docs/reliability.md, row by row: each malformed or hostile input is given to the command a user
// would run, which must exit non-zero without crashing, print one line naming the file (or flag)
// and the problem, and leave nothing written or half-written. The test also writes the table it
// checked and compares it with the one in docs/reliability.md, so the page cannot drift:
//   TOPONAV_UPDATE_DOCS=1 ./build/tests/toponav_tests --gtest_filter='Reliability.*'
// rewrites that table from the messages actually printed.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/weights_io.h"
#include "tests/app/cli_run.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void write(const fs::path& f, const std::string& text) {
  fs::create_directories(f.parent_path());
  std::ofstream(f, std::ios::binary) << text;
}
std::string s(const fs::path& p) { return p.string(); }

/// The tests' own furniture catalogue, whether or not ctest runs the test: the fixture building,
/// and so the messages the table shows (line numbers, step counts), are the same everywhere.
std::string env() {
  return "TOPONAV_FURNITURE_CATALOGUE=" + std::string(TOPONAV_TEST_FURNITURE_CATALOGUE) +
         " TOPONAV_FURNITURE_CACHE=" + std::string(TOPONAV_TEST_FURNITURE_CACHE);
}

/// One building, its episodes, an eval run of them and a trace: what the rows break.
struct Fixture {
  fs::path root = fs::path(TOPONAV_TEST_OUTPUT) / ("reliability_" + std::to_string(::getpid()));
  fs::path buildings = root / "buildings", episodes = root / "episodes.json", results = root / "results";
  fs::path building, trace;
  std::string viewpoint;  //!< a viewpoint of `building`

  Fixture() {
    fs::remove_all(root);
    fs::create_directories(root);
    auto run = [&](const std::string& args) {
      const auto r = toponav::test::run_toponav("reliability", args, env());
      if (r.code != 0) ADD_FAILURE() << args << ": " << r.err;
    };
    run("gen --split test --count 1 --seed 3 --out " + s(buildings));
    building = fs::directory_iterator(buildings)->path();
    run("episodes --buildings " + s(buildings) + " --task area --count 4 --seed 1 --out " + s(episodes));
    run("eval --buildings " + s(buildings) + " --episodes " + s(episodes) + " --agent G*,P*,M --quiet --out " + s(results));
    trace = fs::directory_iterator(results / "traces")->path();
    viewpoint = json::parse(read(building / "connectivity.json"))[0]["image_id"].get<std::string>();
  }
  /// A copy of the building (to break) under `dir`/buildings/, with the same id.
  fs::path copy_building(const fs::path& dir) const {
    const fs::path to = dir / "buildings" / building.filename();
    fs::create_directories(to.parent_path());
    fs::copy(building, to, fs::copy_options::recursive);
    return to;
  }
  /// A copy of the building under D whose JSON file `name` `edit` changed; returns `info` of it.
  std::string info_with(const fs::path& D, const std::string& name, const std::function<void(json&)>& edit) const {
    const fs::path c = copy_building(D);
    json j = json::parse(read(c / name));
    edit(j);
    write(c / name, j.dump());
    return "info " + s(c);
  }
  /// `episodes` with entry 0's field `key` set to `value`, written to `file`.
  void episodes_with(const fs::path& file, const std::string& key, const json& value, size_t entry = 0) const {
    json e = json::parse(read(episodes));
    e[entry][key] = value;
    write(file, e.dump(1));
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

/// One row of the table.
struct Row {
  std::string input;   //!< what is wrong, as the table says it
  std::string expect;  //!< the part of the one-line message the row pins ({D} = the row's folder)
  /// Makes the hostile input under the row's folder D and returns the command's arguments;
  /// everything the command may write goes under D/out (checked absent afterwards).
  std::function<std::string(const fs::path& D)> setup;
  std::string keep;    //!< a file under D that must keep its bytes ("" = none)
};

std::string eval_cmd(const fs::path& buildings, const fs::path& episodes, const fs::path& D, const std::string& agent = "G*,P*,M") {
  return "eval --buildings " + s(buildings) + " --episodes " + s(episodes) + " --agent " + agent + " --quiet --out " + s(D / "out");
}

std::vector<Row> rows() {
  const Fixture& f = fixture();
  const std::string vp = f.viewpoint, b = s(f.building);
  std::vector<Row> r = {
      {"`pano --heading nan`", "--heading: not a finite angle in degrees (|value| <= 1e6): nan",
       [=](const fs::path& D) { return "pano " + b + " --viewpoint " + vp + " --heading nan --out " + s(D / "out" / "p.png"); }},
      {"`pano --heading inf`", "--heading: not a finite angle in degrees (|value| <= 1e6): inf",
       [=](const fs::path& D) { return "pano " + b + " --viewpoint " + vp + " --heading inf --out " + s(D / "out" / "p.png"); }},
      {"`pano` of a viewpoint the building lacks", "viewpoint 'nowhere' not found",
       [=](const fs::path& D) { return "pano " + b + " --viewpoint nowhere --out " + s(D / "out" / "p.png"); }},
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
      {"an episode whose goal no path reaches", "cannot be reached from start viewpoint",
       [=](const fs::path& D) {
         const fs::path c = f.copy_building(D);
         json j = json::parse(read(c / "connectivity.json"));
         for (auto& e : j)
           for (auto&& u : e["unobstructed"]) u = false;  // every viewpoint on its own
         write(c / "connectivity.json", j.dump());
         return eval_cmd(c.parent_path(), f.episodes, D);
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
      {"episodes file truncated", "e.json: malformed JSON",
       [=](const fs::path& D) {
         const std::string t = read(f.episodes);
         write(D / "e.json", t.substr(0, t.size() - 40));
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"episodes file: a heading of 1e400", "e.json: malformed JSON: number overflow",
       [=](const fs::path& D) {
         write(D / "e.json", R"([{"scan": "x", "path_id": "p", "heading": 1e400}])");
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"episodes file: a heading that is a string", "e.json",
       [=](const fs::path& D) {
         f.episodes_with(D / "e.json", "heading", "north");
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"episodes file: the last entry starts at an unknown viewpoint", "start viewpoint nowhere is not in building",
       [=](const fs::path& D) {
         const size_t last = json::parse(read(f.episodes)).size() - 1;
         json path = json::parse(read(f.episodes))[last]["path"];
         path[0] = "nowhere";
         f.episodes_with(D / "e.json", "path", path, last);
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"episodes file: a duplicate path_id", "e.json",
       [=](const fs::path& D) {
         json e = json::parse(read(f.episodes));
         e[1]["path_id"] = e[0]["path_id"];
         write(D / "e.json", e.dump());
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"episodes file: a building the folder lacks", "building of episode",
       [=](const fs::path& D) {
         f.episodes_with(D / "e.json", "scan", "no_such_scan");
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"a REVERIE-style entry without its objId's object", "e.json",
       [=](const fs::path& D) {
         json e = json::parse(read(f.episodes));
         e[0]["objId"] = 99999;
         e[0]["id"] = "r0";
         write(D / "e.json", e.dump());
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"a folder given as the episodes file", "{D}: is a folder, not an episodes file",
       [=](const fs::path& D) { return eval_cmd(f.buildings, D, D); }},
      {"an unknown agent slot (`--agent G,X`)", "G,X",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D, "G,X"); }},
      {"`eval --out` onto an existing file", "{D}/out",
       [=](const fs::path& D) {
         write(D / "out", "my notes");
         return eval_cmd(f.buildings, f.episodes, D);
       },
       "out"},
      {"`eval --out` a folder holding a user's file", "holds files toponav did not write (notes.txt)",
       [=](const fs::path& D) {
         write(D / "out" / "notes.txt", "mine");
         return eval_cmd(f.buildings, f.episodes, D);
       },
       "out/notes.txt"},
      {"`eval --resume` of another run", "cannot resume",
       [=](const fs::path& D) {
         fs::create_directories(D / "out");
         fs::copy(f.results, D / "out", fs::copy_options::recursive);
         json run = json::parse(read(D / "out" / "run.json"));
         run["complete"] = false;
         write(D / "out" / "run.json", run.dump());
         fs::create_directories(D / "out" / "partial");
         for (const char* n : {"results.json", "outcomes.json", "metrics.json"}) fs::rename(D / "out" / n, D / "out" / "partial" / n);
         return eval_cmd(f.buildings, f.episodes, D, "G*,P*") + " --resume";
       },
       "out/run.json"},
      {"`eval --shard 4/4`", "--shard 4/4: I counts from 0",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D) + " --shard 4/4"; }},
      {"`eval --threads 100000`", "--threads",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D) + " --threads 100000"; }},
      {"`episodes --count 2147483647`", "--count",
       [=](const fs::path& D) { return "episodes --buildings " + s(f.buildings) + " --count 2147483647 --out " + s(D / "out"); }},
      {"`train perception --lr nan`", "--lr: 'nan' is not a finite number",
       [=](const fs::path& D) { return "train perception --buildings " + s(f.buildings) + " --lr nan --out " + s(D / "out"); }},
      {"`train perception --lr 1e30`", "--lr",
       [=](const fs::path& D) { return "train perception --buildings " + s(f.buildings) + " --lr 1e30 --out " + s(D / "out"); }},
      {"a weight file cut short", "w.tnw",
       [=](const fs::path& D) {
         const std::string t = read(fs::path(TOPONAV_SOURCE_DIR) / "resources/models/predictor.tnw");
         write(D / "w.tnw", t.substr(0, t.size() / 3));
         return eval_cmd(f.buildings, f.episodes, D, "G,P*,M") + " --predictor " + s(D / "w.tnw");
       }},
      {"a weight file with one byte flipped", "w.tnw",
       [=](const fs::path& D) {
         std::string t = read(fs::path(TOPONAV_SOURCE_DIR) / "resources/models/predictor.tnw");
         t[t.size() - 9] ^= 0x40;
         write(D / "w.tnw", t);
         return eval_cmd(f.buildings, f.episodes, D, "G,P*,M") + " --predictor " + s(D / "w.tnw");
       }},
      {"a weight file that is text", "w.tnw",
       [=](const fs::path& D) {
         write(D / "w.tnw", "not weights\n");
         return eval_cmd(f.buildings, f.episodes, D, "G,P*,M") + " --navigator " + s(D / "w.tnw");
       }},
      {"a same-room weight file (valid checksum) whose meta declares 60,000-wide layers", "w.tnw: its architecture declares",
       [=](const fs::path& D) {
         toponav::models::save_weights(D / "w.tnw", {{"meta", toponav::models::constant(toponav::models::Tensor::from({9}, {2, 64, 2, 5, 6, 3, 60000, 60000, 8}))}});
         return "eval-localizer --buildings " + s(f.buildings) + " --weights " + s(D / "w.tnw") + " --out " + s(D / "out.json");
       }},
      {"results: outcomes.json of the wrong type", "outcomes.json: not a JSON array",
       [=](const fs::path& D) {
         fs::create_directories(D / "res");
         fs::copy(f.results, D / "res", fs::copy_options::recursive);
         write(D / "res" / "outcomes.json", "{}");
         return "diff " + s(D / "res") + " " + s(f.results);
       }},
      {"results: an outcome missing its success", "\"success\"",
       [=](const fs::path& D) {
         fs::create_directories(D / "res");
         fs::copy(f.results, D / "res", fs::copy_options::recursive);
         json o = json::parse(read(D / "res" / "outcomes.json"));
         o[0].erase("success");
         write(D / "res" / "outcomes.json", o.dump());
         return "plot --results " + s(D / "res") + " --out " + s(D / "out");
       }},
      {"a trace whose room_edges hold -3", "room",
       [=](const fs::path& D) {
         json t = json::parse(read(f.trace));
         for (auto& step : t["steps"]) step["graph"]["room_edges"] = json::array({json::array({0, -3})});
         write(D / "t.json", t.dump());
         return "render --trace " + s(D / "t.json") + " --out " + s(D / "out");
       }},
      {"a trace whose current camera is -100000000", "t.json",
       [=](const fs::path& D) {
         json t = json::parse(read(f.trace));
         t["steps"][0]["camera"] = -100000000;
         write(D / "t.json", t.dump());
         return "render --trace " + s(D / "t.json") + " --out " + s(D / "out");
       }},
      {"a trace cut short", "t.json: malformed JSON",
       [=](const fs::path& D) {
         // cut after its first key, so the message does not depend on the run's numbers (which
         // differ in their last digits between compilers)
         const std::string t = read(f.trace);
         write(D / "t.json", t.substr(0, t.find(':') + 1));
         return "export --trace " + s(D / "t.json") + " --step 0 --format dot --out " + s(D / "out");
       }},
      {"`render --override` at a step past the end", "--override",
       [=](const fs::path& D) { return "render --trace " + s(f.trace) + " --override 999:STOP --out " + s(D / "out"); }},
      {"`merge` with a shard missing", "shard 1/2 missing",
       [=](const fs::path& D) {
         const auto r = toponav::test::run_toponav("reliability", eval_cmd(f.buildings, f.episodes, D / "s0") + " --shard 0/2", env());
         EXPECT_EQ(r.code, 0) << r.err;
         return "merge " + s(D / "s0" / "out") + " --out " + s(D / "out");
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
      {"an unknown flag", "--no-such-flag",
       [=](const fs::path& D) { return "info " + s(D) + " --no-such-flag"; }},
      // found by a hostile-input sweep on 2026-12-24 (session 28)
      {"`pano --out` a FIFO (a device node was replaced by the PNG)", "pipe.png: is a FIFO, not a regular file",
       [=](const fs::path& D) {
         EXPECT_EQ(::mkfifo((D / "pipe.png").c_str(), 0666), 0);
         return "pano " + b + " --viewpoint " + vp + " --size 8x4 --out " + s(D / "pipe.png");
       }},
      {"`pano --out` a symbolic link to nothing", "link.png: is a symbolic link to nothing",
       [=](const fs::path& D) {
         fs::create_symlink(D / "out" / "none.png", D / "link.png");
         return "pano " + b + " --viewpoint " + vp + " --size 8x4 --out " + s(D / "link.png");
       }},
      {"`eval --max-steps 0`", "--max-steps: Value 0 not in range 1 to 100000",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D) + " --max-steps 0"; }},
      {"episodes file: ids 'a/b' and 'a_b' (their traces would share one file)", "would share the trace file a_b_0.json",
       [=](const fs::path& D) {
         json e = json::parse(read(f.episodes));
         e[0]["path_id"] = "a/b";
         e[1]["path_id"] = "a_b";
         write(D / "e.json", e.dump());
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"episodes file: a scan that is a path out of --buildings", "'scan' \"../elsewhere\" is not a building folder's name",
       [=](const fs::path& D) {
         f.episodes_with(D / "e.json", "scan", "../elsewhere");
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"episodes file: an objId of 2^32 (was read as object 0)", "'objId' is not an object id",
       [=](const fs::path& D) {
         f.episodes_with(D / "e.json", "objId", 4294967296ll);
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"a trace whose trajectory is not of its building (rendered another building's panoramas)", "trajectory viewpoint nowhere is not a viewpoint of building",
       [=](const fs::path& D) {
         json t = json::parse(read(f.trace));
         t["trajectory"][0] = "nowhere";
         write(D / "t.json", t.dump());
         return "render --trace " + s(D / "t.json") + " --step 0 --out " + s(D / "out");
       }},
      {"`episodes --out` onto a user's notes (they were replaced)", "notes.txt: exists and is not a JSON file",
       [=](const fs::path& D) {
         write(D / "notes.txt", "my notes");
         return "episodes --buildings " + s(f.buildings) + " --count 2 --out " + s(D / "notes.txt");
       },
       "notes.txt"},
      {"`pano --out` onto a user's text file", "a.png: exists and is not a PNG image",
       [=](const fs::path& D) {
         write(D / "a.png", "not a picture");
         return "pano " + b + " --viewpoint " + vp + " --size 8x4 --out " + s(D / "a.png");
       },
       "a.png"},
      {"`eval-mapping` of a run whose trace is missing (it scored the others, exit 0)", "missing: outcomes.json lists entry",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "r", fs::copy_options::recursive);
         fs::remove(*fs::directory_iterator(D / "r" / "traces"));
         return "eval-mapping --results " + s(D / "r") + " --out " + s(D / "out" / "m.json");
       }},
      {"`eval --shard ''` (it ran unsharded)", "--shard: is empty",
       [=](const fs::path& D) { return eval_cmd(f.buildings, f.episodes, D) + " --shard ''"; }},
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
      {"`map --floor -5` (drew every floor, exit 0)", "--floor -5: no such floor (floors: 0",
       [=](const fs::path& D) { return "map " + b + " --floor -5 --out " + s(D / "out" / "m.png"); }},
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
      {"an episodes file that is a FIFO", "pipe.json: is a FIFO, not an episodes file",
       [=](const fs::path& D) {
         EXPECT_EQ(::mkfifo((D / "pipe.json").c_str(), 0666), 0);
         return eval_cmd(f.buildings, D / "pipe.json", D);
       }},
      {"a weight file that is a FIFO", "pipe.tnw: is a FIFO, not a weight file",
       [=](const fs::path& D) {
         EXPECT_EQ(::mkfifo((D / "pipe.tnw").c_str(), 0666), 0);
         return eval_cmd(f.buildings, f.episodes, D, "G,P*,M") + " --predictor " + s(D / "pipe.tnw");
       }},
      {"episodes file: a path_id of 251 characters (its trace could not be written, after the run)",
       "episode 0: instr_id is 253 bytes; files are named after it, so at most 225",
       [=](const fs::path& D) {
         f.episodes_with(D / "e.json", "path_id", std::string(251, 'p'));
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"`episodes --out` the building.json of its own --buildings (it was replaced)", "building.json: is also this command's output, which it replaces",
       [=](const fs::path& D) {
         const fs::path c = f.copy_building(D);
         return "episodes --buildings " + s(c.parent_path()) + " --task area --count 2 --out " + s(c / "building.json");
       }, "buildings/" + f.building.filename().string() + "/building.json"},
      {"`eval --episodes E --out E --force` (the episodes file was replaced by results)", "e.json: is also this command's output, which it replaces",
       [=](const fs::path& D) {
         fs::copy_file(f.episodes, D / "e.json");
         return "eval --buildings " + s(f.buildings) + " --episodes " + s(D / "e.json") + " --agent G*,P*,M --quiet --out " +
                s(D / "e.json") + " --force";
       }, "e.json"},
      {"`merge S0 S1 --out S0` (shard 0 was replaced by the merge)", "run.json: lies inside this command's output",
       [=](const fs::path& D) {
         for (int i = 0; i < 2; ++i) {
           const auto r = toponav::test::run_toponav(
               "reliability", eval_cmd(f.buildings, f.episodes, D / ("s" + std::to_string(i))) + " --shard " + std::to_string(i) + "/2", env());
           EXPECT_EQ(r.code, 0) << r.err;
         }
         return "merge " + s(D / "s0" / "out") + " " + s(D / "s1" / "out") + " --out " + s(D / "s0" / "out");
       }, "s0/out/run.json"},
      {"`eval-mapping --append-md` a FIFO (it waited for a reader forever)", "pipe.md: is a FIFO",
       [=](const fs::path& D) {
         EXPECT_EQ(::mkfifo((D / "pipe.md").c_str(), 0666), 0);
         return "eval-mapping --results " + s(f.results) + " --append-md " + s(D / "pipe.md") + " --out " + s(D / "out" / "m.json");
       }},
      {"`eval-mapping --append-md` a JSON file (a table was appended to it)", "e.json: exists and is a JSON file, not Markdown to append to",
       [=](const fs::path& D) {
         fs::copy_file(f.episodes, D / "e.json");
         return "eval-mapping --results " + s(f.results) + " --append-md " + s(D / "e.json") + " --out " + s(D / "out" / "m.json");
       }, "e.json"},
      {"`eval-mapping --out F --append-md F`", "is given as both --out and --append-md",
       [=](const fs::path& D) {
         return "eval-mapping --results " + s(f.results) + " --append-md " + s(D / "out" / "m.json") + " --out " + s(D / "out" / "m.json");
       }},
      {"`train perception --out F --curve F` (the weights were lost)", "is given as both --out and --curve",
       [=](const fs::path& D) {
         return "train perception --buildings " + s(f.buildings) + " --epochs 1 --quiet --out " + s(D / "out" / "w.png") + " --curve " + s(D / "out" / "w.png");
       }},
      {"`pano --heading ''` (it rendered at 0 degrees)", "--heading: is empty",
       [=](const fs::path& D) { return "pano " + b + " --viewpoint " + vp + " --heading '' --out " + s(D / "out" / "p.png"); }},
      {"`render --results R --episode ''` (it rendered every episode)", "--episode: is empty",
       [=](const fs::path& D) { return "render --results " + s(f.results) + " --episode '' --out " + s(D / "out"); }},
      {"episodes file: a path viewpoint the building lacks (ran, then its trace could not be drawn)", "path viewpoint 1 (nowhere) is not in building",
       [=](const fs::path& D) {
         json e = json::parse(read(f.episodes));
         e[0]["path"][1] = "nowhere";
         write(D / "e.json", e.dump(1));
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"episodes file: a heading of 1e300 (ran; render then failed naming no file)", "'heading' is beyond 1e6 radians",
       [=](const fs::path& D) {
         f.episodes_with(D / "e.json", "heading", 1e300);
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"a trace whose step 1 stands at a viewpoint the building lacks (`map --trace` drew it)", "step 1: viewpoint nowhere is not a viewpoint of building",
       [=](const fs::path& D) {
         json t = json::parse(read(f.trace));
         t["steps"][1]["viewpoint"] = "nowhere";
         write(D / "t.json", t.dump());
         return "map " + b + " --trace " + s(D / "t.json") + " --out " + s(D / "out" / "m.png");
       }},
      {"a trace whose step 1 says it is step 7", "step 1 says it is step 7",
       [=](const fs::path& D) {
         json t = json::parse(read(f.trace));
         t["steps"][1]["step"] = 7;
         write(D / "t.json", t.dump());
         return "export --trace " + s(D / "t.json") + " --step 0 --format dot --out " + s(D / "out");
       }},
      {"a trace whose building is \"../x\" (render followed it out of the buildings root)", "building \"../x\" is not a building folder's name",
       [=](const fs::path& D) {
         json t = json::parse(read(f.trace));
         t["building"] = "../x";
         write(D / "t.json", t.dump());
         return "render --trace " + s(D / "t.json") + " --step 0 --out " + s(D / "out");
       }},
      {"a trace whose panorama size is 100000x100000 (the error named no file)", "t.json: bad trace: render size 100000x100000 is outside 1..16384",
       [=](const fs::path& D) {
         json t = json::parse(read(f.trace));
         t["render"]["width"] = 100000;
         t["render"]["height"] = 100000;
         write(D / "t.json", t.dump());
         return "render --trace " + s(D / "t.json") + " --step 0 --out " + s(D / "out");
       }},
      {"a type-Markov table whose counts are 1.7e308 (the sums overflowed)", "t.json: count 'hkl' is beyond 1e12",
       [=](const fs::path& D) {
         write(D / "t.json", R"({"format": "toponav-type-markov", "version": 1, "buildings": 1, "counts": {"h": {"k": {"l": 1.7e308}}}})");
         return eval_cmd(f.buildings, f.episodes, D, "G,P*,M") + " --predictor " + s(D / "t.json");
       }},
      {"a type-Markov table with no counts", "t.json: holds no counts",
       [=](const fs::path& D) {
         write(D / "t.json", R"({"format": "toponav-type-markov", "version": 1, "buildings": 1, "counts": {}})");
         return eval_cmd(f.buildings, f.episodes, D, "G,P*,M") + " --predictor " + s(D / "t.json");
       }},
      {"`info` of a folder of buildings (\"connectivity.json: cannot open\")", "is a folder of buildings, not a building; give one of them",
       [=](const fs::path&) { return "info " + s(f.buildings); }},
      {"episodes file: a start viewpoint that is excluded (read as an unreachable goal)", "is excluded from building",
       [=](const fs::path& D) {
         const fs::path c = f.copy_building(D);
         json conn = json::parse(read(c / "connectivity.json"));
         conn[0]["included"] = false;
         write(c / "connectivity.json", conn.dump());
         f.episodes_with(D / "e.json", "path", json::array({conn[0]["image_id"]}));
         return eval_cmd(c.parent_path(), D / "e.json", D);
       }},
      {"`pano --out` a loop of symbolic links", "loop.png: is a loop of symbolic links",
       [=](const fs::path& D) {
         fs::create_symlink(D / "loop.png", D / "loop.png");
         return "pano " + b + " --viewpoint " + vp + " --size 8x4 --out " + s(D / "loop.png");
       }},
      {"`import-mp3d --scans` listing \"# comment\" (the error came after a progress line)", "\"# comment\" is not a scan id",
       [=](const fs::path& D) {
         write(D / "scans.txt", "# comment\n");
         return "import-mp3d --connectivity " + s(D) + " --labels " + s(f.building / "vp2room_label.json") + " --scans " +
                s(D / "scans.txt") + " --out " + s(D / "out");
       }},
      {"results: an outcome of -4 steps (plot, diff, render and merge took it)", "\"steps\" is not a step count in 0 .. 100000",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "res", fs::copy_options::recursive);
         json o = json::parse(read(D / "res" / "outcomes.json"));
         o[0]["steps"] = -4;
         write(D / "res" / "outcomes.json", o.dump());
         return "plot --results " + s(D / "res") + " --out " + s(D / "out");
       }},
      {"results: an outcome whose nav_error is 1e308 (merge's metrics said 2e307)", "\"nav_error\" is not a length in [0, 1e6] m",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "res", fs::copy_options::recursive);
         json o = json::parse(read(D / "res" / "outcomes.json"));
         o[0]["nav_error"] = 1e308;
         write(D / "res" / "outcomes.json", o.dump());
         return "diff " + s(D / "res") + " " + s(f.results);
       }},
      {"results: an outcome tagged \"bogus\"", "unknown tag \"bogus\"",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "res", fs::copy_options::recursive);
         json o = json::parse(read(D / "res" / "outcomes.json"));
         o[0]["tags"] = json::array({"bogus"});
         write(D / "res" / "outcomes.json", o.dump());
         return "render --results " + s(D / "res") + " --out " + s(D / "out");
       }},
      {"`eval-mapping` given one run twice (scored twice)", "is given twice as --results",
       [=](const fs::path& D) {
         return "eval-mapping --results " + s(f.results) + " --results " + s(f.results) + "/. --out " + s(D / "out" / "m.json");
       }},
      {"`plot --buildings` a file (exit 0 with a warning)", "--buildings: not a folder of buildings",
       [=](const fs::path& D) { return "plot --results " + s(f.results) + " --buildings " + s(f.episodes) + " --out " + s(D / "out"); }},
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
      {"results: one entry's trace copied over another's (plot, eval-mapping and render took it)", "the trace of",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "res", fs::copy_options::recursive);
         std::vector<fs::path> traces;
         for (const auto& e : fs::directory_iterator(D / "res" / "traces")) traces.push_back(e.path());
         std::sort(traces.begin(), traces.end());
         fs::copy_file(traces[0], traces[1], fs::copy_options::overwrite_existing);
         return "eval-mapping --results " + s(D / "res") + " --out " + s(D / "out" / "m.json");
       }},
      {"a type-Markov table with a negative count", "t.json: count 'hkl' is not a non-negative number",
       [=](const fs::path& D) {
         write(D / "t.json", R"({"format": "toponav-type-markov", "version": 1, "buildings": 1, "counts": {"h": {"k": {"l": -3}}}})");
         return eval_cmd(f.buildings, f.episodes, D, "G,P*,M") + " --predictor " + s(D / "t.json");
       }},
  };
  return r;
}

/// What the doc shows of a message: the row's folder as DIR, the fixture's as FIXTURE.
std::string shown(std::string m, const fs::path& D) {
  auto replace_all = [&](const std::string& from, const std::string& to) {
    for (size_t p = 0; (p = m.find(from, p)) != std::string::npos; p += to.size()) m.replace(p, from.size(), to);
  };
  replace_all(s(D), "DIR");
  replace_all(s(fixture().root), "FIXTURE");
  replace_all(std::string(TOPONAV_SOURCE_DIR) + "/", "");
  while (!m.empty() && m.back() == '\n') m.pop_back();
  replace_all("|", "\\|");
  return m;
}

}  // namespace

TEST(Reliability, EveryHostileInputOfTheTableIsOneLineNonZeroAndWritesNothing) {
  const Fixture& f = fixture();
  ASSERT_TRUE(fs::exists(f.trace)) << "fixture not built";
  std::string table = "| # | input | the one line it gets |\n|---|---|---|\n";
  const std::vector<Row> all = rows();
  EXPECT_GE(all.size(), 30u);
  for (size_t i = 0; i < all.size(); ++i) {
    const Row& row = all[i];
    const fs::path D = f.root / ("row" + std::to_string(i + 1));
    fs::remove_all(D);
    fs::create_directories(D);
    std::string args;
    try {
      args = row.setup(D);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "row " << i + 1 << " (" << row.input << "): its setup threw " << e.what();
      continue;
    }
    const std::string kept = row.keep.empty() ? "" : read(D / row.keep);
    const auto r = toponav::test::run_toponav("reliability", args, env());
    SCOPED_TRACE("row " + std::to_string(i + 1) + ": " + row.input + "\n  toponav " + args);
    EXPECT_GT(r.code, 0) << r.err;
    EXPECT_LT(r.code, 128) << "crashed: " << r.err;
    // one error line, the last (a long command may have printed progress lines before it)
    const size_t last = r.err.rfind('\n', r.err.size() >= 2 ? r.err.size() - 2 : 0);
    const std::string error_line = last == std::string::npos ? r.err : r.err.substr(last + 1);
    EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r.err;
    EXPECT_EQ(error_line.rfind("toponav: ", 0), 0u) << "the last line is not toponav's error: " << r.err;
    size_t errors = 0;
    for (size_t p = 0; (p = r.err.find("toponav: ", p)) != std::string::npos; ++p) errors += p == 0 || r.err[p - 1] == '\n';
    EXPECT_EQ(errors, 1u) << r.err;
    std::string expect = row.expect;
    if (const size_t p = expect.find("{D}"); p != std::string::npos) expect.replace(p, 3, s(D));
    EXPECT_NE(error_line.find(expect), std::string::npos) << "expected \"" << expect << "\" in: " << error_line;
    if (row.keep.empty()) {
      EXPECT_FALSE(fs::exists(D / "out")) << "written: " << s(D / "out");
    } else {
      EXPECT_EQ(read(D / row.keep), kept) << row.keep << " changed";
    }
    EXPECT_EQ(toponav::test::leftovers(D), 0);
    table += "| " + std::to_string(i + 1) + " | " + row.input + " | `" + shown(error_line, D) + "` |\n";
  }
  // the page shows exactly the messages printed here
  const fs::path page = fs::path(TOPONAV_SOURCE_DIR) / "docs" / "reliability.md";
  const std::string begin = "<!-- table: tests/app/test_reliability.cpp -->\n", end = "<!-- end of table -->";
  std::string doc = read(page);
  const size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos) << page;
  ASSERT_NE(b, std::string::npos) << page;
  if (std::getenv("TOPONAV_UPDATE_DOCS")) {
    doc.replace(a + begin.size(), b - a - begin.size(), table);
    std::ofstream(page, std::ios::binary) << doc;
    return;
  }
  const bool same = doc.substr(a + begin.size(), b - a - begin.size()) == table;
  EXPECT_TRUE(same) << "docs/reliability.md's table is not what the commands print (TOPONAV_UPDATE_DOCS=1 rewrites it); "
                       "the table printed:\n" << table;
}

// eval-mapping scores every entry of a run, in outcomes.json's order (the table's row checks the
// refusal when a trace is missing; this, that a whole run still scores).
TEST(Reliability, EvalMappingScoresEveryEntryOfARun) {
  const Fixture& f = fixture();
  const fs::path out = f.root / "mapping.json";
  fs::remove(out);
  const auto r = toponav::test::run_toponav("reliability", "eval-mapping --results " + s(f.results) + " --out " + s(out), env());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(read(out));
  const size_t entries = json::parse(read(f.results / "outcomes.json")).size();
  EXPECT_EQ(j["runs"][0]["episodes"].get<size_t>(), entries) << j.dump();
}
