// The executable's contract: one-line errors with a non-zero exit, nothing half-written.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/app/cli_run.h"

namespace fs = std::filesystem;

namespace {

using toponav::test::CliRun;

CliRun run(const std::string& args) { return toponav::test::run_toponav("cli", args); }

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(TOPONAV_TEST_OUTPUT) / "cli" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

}  // namespace

TEST(Cli, InfoOnMissingBuilding) {
  const CliRun r = run("info /nonexistent/building");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/building"), std::string::npos) << r.err;
}

TEST(Cli, WrongFlag) {
  const CliRun r = run("gen --out x --bogus");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
}

TEST(Cli, GenOntoAFileFailsAndWritesNothing) {
  const fs::path file = scratch("a_file");
  std::ofstream(file) << "keep me";
  const CliRun r = run("gen --split val --count 1 --quiet --out " + file.string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  std::ifstream in(file);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "keep me");
}

TEST(Cli, GenWithoutTheFurnitureCatalogueSaysSoInOneLineAndWritesNothing) {
  // Boxes instead of the catalogue's models would be other buildings under the same ids.
  const fs::path out = scratch("gen_no_catalogue");
  const fs::path missing = fs::path(TOPONAV_TEST_OUTPUT) / "cli" / "no_such_catalogue";
  const CliRun r = toponav::test::run_toponav("cli", "gen --split test --count 1 --quiet --out " + out.string(),
                                              "TOPONAV_FURNITURE_CATALOGUE=" + missing.string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(missing.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sweethome3d-furniture"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, GenInfoMapPanoEndToEnd) {
  const fs::path out = scratch("e2e");
  ASSERT_EQ(run("gen --split test --count 1 --seed 5 --quiet --out " + out.string()).code, 0);
  fs::path b;
  for (const auto& e : fs::directory_iterator(out)) b = e.path();
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(run("info " + b.string()).code, 0);
  EXPECT_EQ(run("info --json " + b.string()).code, 0);
  EXPECT_EQ(run("map " + b.string() + " --out " + (out.parent_path() / "e2e_map.png").string()).code, 0);
  EXPECT_TRUE(fs::exists(out.parent_path() / "e2e_map.png"));
  std::ifstream conn(b / "connectivity.json");
  std::string text((std::istreambuf_iterator<char>(conn)), {});
  const auto p = text.find("\"image_id\":\"");
  ASSERT_NE(p, std::string::npos);
  const std::string vp = text.substr(p + 12, 32);
  const fs::path png = out.parent_path() / "e2e_pano.png";
  EXPECT_EQ(run("pano " + b.string() + " --viewpoint " + vp + " --size 128x64 --out " + png.string()).code, 0);
  EXPECT_TRUE(fs::exists(png));
  const CliRun bad = run("pano " + b.string() + " --viewpoint nowhere --out " + png.string() + ".2.png");
  EXPECT_NE(bad.code, 0);
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
  EXPECT_FALSE(fs::exists(png.string() + ".2.png"));
}

TEST(Cli, CorruptBuildingIsAOneLineErrorNamingTheFile) {
  const fs::path out = scratch("corrupt");
  ASSERT_EQ(run("gen --split val --count 1 --seed 3 --quiet --out " + out.string()).code, 0);
  fs::path b;
  for (const auto& e : fs::directory_iterator(out)) b = e.path();
  {
    std::ofstream f(b / "building.json", std::ios::trunc);
    f << "{\"version\": 7, \"floors\": []";
  }
  CliRun r = run("info " + b.string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find((b / "building.json").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("malformed JSON"), std::string::npos) << r.err;
  fs::remove(b / "building.json");
  fs::remove(b / "mesh.glb");  // now a graph-only building: pano must refuse in one line
  r = run("pano " + b.string() + " --viewpoint x --out " + (out.parent_path() / "never.png").string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(out.parent_path() / "never.png"));
}

TEST(Cli, DemoRunsAndWarnsWhenItsSetsComeFromAnotherGenerator) {
  const fs::path dir = scratch("demo");
  const CliRun first = run("demo --out " + dir.string());
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_TRUE(fs::exists(dir / "demo" / "0_0" / "trace.json"));
  EXPECT_TRUE(fs::exists(dir / "demo" / "0_0" / "map.png"));
  EXPECT_EQ(first.err.find("another version of the generator"), std::string::npos) << first.err;
  // Sets the current generator would not make (here: every test building's graph file altered).
  int altered = 0;
  for (const auto& e : fs::directory_iterator(dir / "buildings" / "test"))
    if (fs::exists(e.path() / "connectivity.json")) std::ofstream(e.path() / "connectivity.json", std::ios::app) << "\n", ++altered;
  ASSERT_GT(altered, 0);
  const CliRun second = run("demo --out " + dir.string());
  EXPECT_EQ(second.code, 0) << second.err;
  EXPECT_NE(second.err.find("another version of the generator"), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("to regenerate\n"), std::string::npos) << second.err;  // one line, saying what to do
}
