// import-mp3d (DESIGN.md Conventions) on small fixtures in MatterSim formats, written here.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/import/mp3d_import.h"
#include "sim/room_graph.h"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace toponav::sim;

namespace {

json entry(const std::string& id, bool included, std::vector<bool> unobstructed, double x) {
  return {{"image_id", id},
          {"pose", {-0.934268, -0.00147015, -0.35657, x, 0.356526, -0.0200643, -0.93407, 1.4484,
                    -0.00578122, -0.999798, 0.0192692, 1.53509, 0, 0, 0, 1}},
          {"included", included},
          {"visible", std::vector<bool>(unobstructed.size(), true)},
          {"unobstructed", unobstructed},
          {"height", 1.52}};
}

json label(const std::string& index, const std::string& code) {
  return {{"name", "x"}, {"region_index", index}, {"region_label", code},
          {"position", {"-2.75254", "3.39863", "-1.50543"}}};
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

json read(const fs::path& file) { return json::parse(std::ifstream(file)); }

std::string bytes(const fs::path& file) {
  std::stringstream s;
  s << std::ifstream(file, std::ios::binary).rdbuf();
  return s.str();
}

void write_text(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

class Mp3dImport : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("toponav_test_mp3d_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) +
             "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "connectivity");
    // scanA: non-contiguous region indices, an excluded viewpoint, a link a1–a3 (links go both
    // ways: a one-way one is refused, test BadInputIsAOneLineErrorAndLeavesOutUntouched).
    conn_a_ = {entry("a0", true, {false, true, true, false}, -5.48891),
               entry("a1", true, {true, false, false, true}, 1e-05),
               entry("a2", false, {true, false, false, false}, 2.0),
               entry("a3", true, {false, true, false, false}, 3.25)};
    conn_a_[0]["extra"] = {{"note", "kept"}};
    // scanB: b2 is an isolated viewpoint, so both graphs are disconnected.
    conn_b_ = {entry("b0", true, {false, true, false}, 0), entry("b1", true, {true, false, false}, 1),
               entry("b2", true, {false, false, false}, 2)};
    labels_ = {{"label_info", {{"label_name", {{"a", "bathroom"}, {"k", "kitchen"}, {"-", "No label"}}},
                               {"label2index", {{"a", 0}, {"k", 10}}}}},
               {"pano_info",
                {{"scanA", {{"a0", label("5", "k")}, {"a1", label("2", "d")},
                            {"a2", label("5", "k")}, {"a3", label("14", "h")}}},
                 {"scanB", {{"b0", label("0", "b")}, {"b1", label("1", "a")}, {"b2", label("3", "h")}}},
                 {"scanC", {{"c0", label("0", "k")}}}}}};
    write_fixture();
  }
  void TearDown() override { fs::remove_all(root_); }

  void write_fixture() {
    write_text(root_ / "connectivity" / "scanA_connectivity.json", conn_a_.dump());
    write_text(root_ / "connectivity" / "scanB_connectivity.json", conn_b_.dump());
    write_text(labels_file(), labels_.dump());
  }
  fs::path labels_file() const { return root_ / "labels.json"; }
  fs::path out() const { return root_ / "out"; }
  Mp3dImportConfig config(const std::string& scans_text = "") const {
    Mp3dImportConfig c{root_ / "connectivity", labels_file(), {}, out()};
    if (!scans_text.empty()) {
      write_text(root_ / "scans.txt", scans_text);
      c.scans_file = root_ / "scans.txt";
    }
    return c;
  }
  /// Expects a one-line sim::Error naming `file_part`, and nothing left at or next to --out.
  void expect_error(const Mp3dImportConfig& c, const std::string& file_part, const std::string& what) {
    try {
      import_mp3d(c);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file_part), std::string::npos) << what << ": " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << what << ": " << msg;
    }
    for (const std::string& name : listing(root_)) EXPECT_NE(name.rfind(".out", 0), 0u) << name;
  }

  fs::path root_;
  json conn_a_, conn_b_, labels_;
};

}  // namespace

TEST_F(Mp3dImport, ImportsEveryScanWithConnectivityVerbatim) {
  const Mp3dImportResult r = import_mp3d(config());
  EXPECT_EQ(r.scans, (std::vector<std::string>{"scanA", "scanB"}));  // scanC has no connectivity
  EXPECT_EQ(listing(out()), (std::set<std::string>{"scanA", "scanB"}));
  EXPECT_EQ(listing(out() / "scanA"), (std::set<std::string>{"connectivity.json", "vp2room_label.json"}));

  EXPECT_EQ(bytes(out() / "scanA" / "connectivity.json"),
            bytes(root_ / "connectivity" / "scanA_connectivity.json"));
  const json conn = read(out() / "scanA" / "connectivity.json");
  EXPECT_EQ(conn, conn_a_);  // excluded a2 kept, extra field kept
  EXPECT_TRUE(conn[0]["pose"][15].is_number_integer());
  EXPECT_TRUE(conn[1]["unobstructed"][3].get<bool>());
  EXPECT_TRUE(conn[3]["unobstructed"][1].get<bool>());
  const json labels = read(out() / "scanA" / "vp2room_label.json");
  EXPECT_EQ(labels["label_info"], labels_["label_info"]);
  EXPECT_EQ(labels["pano_info"], json({{"scanA", labels_["pano_info"]["scanA"]}}));
  EXPECT_EQ(read(out() / "scanB" / "connectivity.json"), conn_b_);
}

TEST_F(Mp3dImport, DisconnectedScanIsAWarning) {
  const Mp3dImportResult r = import_mp3d(config());
  ASSERT_EQ(r.warnings.size(), 2u);
  for (const std::string& w : r.warnings) EXPECT_EQ(w.rfind("scanB: ", 0), 0u) << w;
  EXPECT_NE(r.warnings[0].find("viewpoint graph not connected"), std::string::npos);
  EXPECT_NE(r.warnings[1].find("room graph not connected"), std::string::npos);
}

TEST_F(Mp3dImport, ImportedFolderLoadsWithTheSameRoomGraph) {
  import_mp3d(config());
  const RoomGraph imported(load_nav_graph(out() / "scanA", "scanA"));
  const RoomGraph direct(Mp3dSource(root_ / "connectivity", labels_file()).read_scan("scanA"));
  ASSERT_EQ(imported.size(), 3);
  ASSERT_EQ(direct.size(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(imported.node(i).region_index, direct.node(i).region_index);
    EXPECT_EQ(imported.node(i).code, direct.node(i).code);
  }
  EXPECT_EQ(imported.node(2).region_index, 14);  // not renumbered
  EXPECT_EQ(imported.edges(), direct.edges());
  EXPECT_EQ(direct.num_edges(), 2);  // d–k, and d–h through the link a1–a3
}

TEST_F(Mp3dImport, ScansFileSelectsScans) {
  const Mp3dImportResult r = import_mp3d(config("  scanB \n\n"));
  EXPECT_EQ(r.scans, (std::vector<std::string>{"scanB"}));
  EXPECT_EQ(listing(out()), (std::set<std::string>{"scanB"}));
}

TEST_F(Mp3dImport, OutHoldsOnlyTheScans) {
  fs::create_directories(out() / "old_scan");
  write_text(out() / "stray.txt", "x");
  import_mp3d(config("scanA\n"));
  EXPECT_EQ(listing(out()), (std::set<std::string>{"scanA"}));
  for (const std::string& name : listing(root_)) EXPECT_NE(name.rfind(".out", 0), 0u) << name;
}

TEST_F(Mp3dImport, NoLabelAndNegativeRegionIndexAreAccepted) {
  labels_["pano_info"]["scanA"]["a1"]["region_label"] = "-";
  labels_["pano_info"]["scanA"]["a3"]["region_index"] = "-1";
  write_fixture();
  const NavGraph g = Mp3dSource(root_ / "connectivity", labels_file()).read_scan("scanA");
  EXPECT_EQ(g.viewpoints[0].region_index, 5);
  EXPECT_EQ(g.viewpoints[0].region_code, 'k');
  for (int i : {1, 3}) {
    EXPECT_EQ(g.viewpoints[i].region_index, -1);
    EXPECT_EQ(g.viewpoints[i].region_code, 0);
  }
  EXPECT_EQ(RoomGraph(g).size(), 1);
  EXPECT_NO_THROW(import_mp3d(config("scanA\n")));
}

TEST_F(Mp3dImport, BadInputIsAOneLineErrorAndLeavesOutUntouched) {
  const std::string conn_a = (root_ / "connectivity" / "scanA_connectivity.json").string();
  const std::string conn_b = (root_ / "connectivity" / "scanB_connectivity.json").string();
  const std::string labels = labels_file().string();
  struct Case {
    std::string what;
    std::function<void()> mutate;
    std::string file;
    std::string scans = "";
  };
  const std::vector<Case> cases = {
      {"malformed connectivity", [&] { write_text(conn_b, "[{\"image_id\": "); }, conn_b},
      {"malformed labels", [&] { write_text(labels, "{\"pano_info\": {"); }, labels},
      {"dangling viewpoint id", [&] { labels_["pano_info"]["scanB"]["ghost"] = label("1", "k"); }, labels},
      {"unknown region code", [&] { labels_["pano_info"]["scanB"]["b1"]["region_label"] = "q"; }, labels},
      {"empty region code", [&] { labels_["pano_info"]["scanB"]["b1"]["region_label"] = ""; }, labels},
      {"region_index not decimal", [&] { labels_["pano_info"]["scanB"]["b1"]["region_index"] = "3a"; }, labels},
      {"region_index a number", [&] { labels_["pano_info"]["scanB"]["b1"]["region_index"] = 3; }, labels},
      {"region_index empty", [&] { labels_["pano_info"]["scanB"]["b1"]["region_index"] = ""; }, labels},
      {"no label_info", [&] { labels_.erase("label_info"); }, labels},
      {"pose of 15 numbers", [&] { conn_b_[1]["pose"].erase(0); }, conn_b},
      {"pose with a string", [&] { conn_b_[1]["pose"][4] = "x"; }, conn_b},
      {"pose of sixteen 1e308s", [&] { conn_b_[1]["pose"] = std::vector<double>(16, 1e308); }, conn_b},
      {"pose translation overflowing float", [&] { conn_b_[1]["pose"][3] = 1e39; }, conn_b},
      {"pose with a scaled rotation", [&] { conn_b_[1]["pose"][0] = 2.0; }, conn_b},
      {"pose with a bad last row", [&] { conn_b_[1]["pose"][12] = 1.0; }, conn_b},
      {"pose that mirrors", [&] {
         for (int k : {0, 4, 8}) conn_b_[1]["pose"][static_cast<size_t>(k)] = -conn_b_[1]["pose"][static_cast<size_t>(k)].get<double>();
       }, conn_b},
      {"unobstructed too long", [&] { conn_b_[2]["unobstructed"].push_back(false); }, conn_b},
      {"a one-way link", [&] { conn_b_[0]["unobstructed"][1] = false; }, conn_b},
      {"no unobstructed", [&] { conn_b_[0].erase("unobstructed"); }, conn_b},
      {"no image_id", [&] { conn_b_[0].erase("image_id"); }, conn_b},
      {"duplicate image_id", [&] { conn_b_[1]["image_id"] = "b0"; }, conn_b},
      {"not an array", [&] { conn_b_ = json::object(); }, conn_b},
      {"listed scan without connectivity", [] {}, "scanC_connectivity.json", "scanA\nscanC\n"},
      {"listed scan without labels", [&] { write_text(root_ / "connectivity" / "scanZ_connectivity.json", "[]"); },
       labels, "scanA\nscanZ\n"},
      {"duplicate scan id", [] {}, "scans.txt", "scanA\nscanA\n"},
      {"scan id with a slash", [] {}, "scans.txt", "../scanA\n"},
  };
  for (const Case& c : cases) {
    SetUp();  // fresh fixture
    fs::create_directories(out());
    write_text(out() / "keep.txt", "previous import");
    c.mutate();
    if (c.what.rfind("malformed", 0) != 0) write_fixture();
    expect_error(config(c.scans), c.file, c.what);
    EXPECT_EQ(listing(out()), (std::set<std::string>{"keep.txt"})) << c.what;
  }
}

TEST_F(Mp3dImport, ErrorCreatesNoOut) {
  labels_["pano_info"]["scanB"]["ghost"] = label("1", "k");
  write_fixture();
  expect_error(config(), "labels.json", "dangling id");
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(Mp3dImport, ScanListRules) {
  write_text(root_ / "s.txt", "a\n\n  b\t\n");
  EXPECT_EQ(read_scan_list(root_ / "s.txt"), (std::vector<std::string>{"a", "b"}));
  write_text(root_ / "s.txt", "\n \n");
  EXPECT_THROW(read_scan_list(root_ / "s.txt"), Error);
  EXPECT_THROW(read_scan_list(root_ / "missing.txt"), Error);
}

TEST_F(Mp3dImport, CliExitCodes) {
  const std::string bin = TOPONAV_BINARY;
  const std::string err = (root_ / "stderr.txt").string();
  auto run = [&](const std::string& extra) {
    const std::string cmd = "'" + bin + "' import-mp3d --connectivity '" + (root_ / "connectivity").string() +
                            "' --labels '" + labels_file().string() + "' --out '" + out().string() + "' " +
                            extra + " >/dev/null 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(run(""), 0);
  EXPECT_EQ(listing(out()), (std::set<std::string>{"scanA", "scanB"}));

  fs::remove_all(out());
  labels_["pano_info"]["scanA"]["a1"]["region_label"] = "q";
  write_fixture();
  EXPECT_NE(run(""), 0);
  EXPECT_FALSE(fs::exists(out()));
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  std::string lines = text.str();
  ASSERT_FALSE(lines.empty());
  lines.pop_back();
  const std::string last = lines.substr(lines.rfind('\n') + 1);  // after progress lines
  EXPECT_EQ(last.rfind("toponav: ", 0), 0u) << lines;
  EXPECT_NE(last.find("labels.json"), std::string::npos) << lines;
}
