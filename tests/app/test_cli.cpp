// The executable's contract: one-line errors with a non-zero exit, nothing half-written.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "engine/perception.h"
#include "tests/app/cli_run.h"

namespace fs = std::filesystem;

namespace {

using toponav::test::CliRun;

CliRun run(const std::string& args) { return toponav::test::run_toponav("cli", args); }

size_t list_size(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_directory();
  return n;
}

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

// What a command prints must reach standard output: `parse … > /dev/full` exited 0 with its
// output lost (found by a hostile-input sweep); now one line naming standard output, exit 1.
TEST(Cli, AFullStandardOutputIsAnError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  const fs::path err = scratch("full_stdout") / "err.txt";
  fs::create_directories(err.parent_path());
  const std::string cmd = std::string(TOPONAV_BINARY) + " parse 'go to the kitchen' >/dev/full 2>" + err.string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(lines(text), 1) << text;
  EXPECT_EQ(text.rfind("toponav: standard output: ", 0), 0u) << text;
}

// Ctrl-C in a command that stops at once (gen, pano, experiment: not eval or render, which stop
// between episodes or frames) left its staging folder or temp file behind, with no message.
TEST(Cli, AnInterruptedGenLeavesNoStagingFolder) {
  const fs::path dir = scratch("interrupted_gen");
  fs::create_directories(dir);
  // start gen, wait until its staging folder exists, then SIGINT it
  const std::string cmd = "cd " + dir.string() + " && (" + TOPONAV_BINARY +
                          " gen --split test --count 300 --seed 50 --out g 2>err.txt & p=$!; "
                          "for i in $(seq 300); do ls -a | grep -q '^\\.g\\.tmp-[0-9a-f]' && echo seen > seen.txt && break; sleep 0.1; done; "
                          "kill -INT $p; wait $p; echo $? > rc.txt; "
                          // the folders go a moment after the process (its threads stop with it)
                          "for i in $(seq 100); do ls -a | grep -q '^\\.g\\.tmp' || break; sleep 0.05; done)";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  auto text = [&](const char* name) {
    std::ifstream in(dir / name);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  ASSERT_EQ(text("seen.txt"), "seen\n") << "gen made no staging folder to interrupt";
  EXPECT_EQ(text("rc.txt"), "130\n");
  EXPECT_EQ(lines(text("err.txt")), 1) << text("err.txt");
  EXPECT_EQ(text("err.txt").rfind("toponav: interrupted", 0), 0u) << text("err.txt");
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"err.txt", "rc.txt", "seen.txt"}));
}

// TOPONAV_FURNITURE_CACHE naming a file: gen printed "building the furniture cache … (once) ..."
// and then failed on "…/textures: cannot create"; now the one line is the reason, before any work.
TEST(Cli, AFurnitureCacheRootThatIsAFileIsOneLineBeforeAnyProgress) {
  const fs::path dir = scratch("furniture_cache_file");
  fs::create_directories(dir);
  std::ofstream(dir / "cache") << "keep me";
  const CliRun r = toponav::test::run_toponav("cli", "gen --split val --count 1 --out " + (dir / "b").string(),
                                              "TOPONAV_FURNITURE_CACHE=" + (dir / "cache").string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find((dir / "cache").string() + ": furniture cache root (TOPONAV_FURNITURE_CACHE): "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is a file, not a folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "b"));
  std::ifstream in(dir / "cache");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), "keep me");
}

// A full disk while the cache stored a texture was taken for a broken model: the model was
// skipped with a warning, the cache finished without it (exit 0, "134 models" where there are 140)
// and every later gen built other buildings from it. A failed write now fails the command and
// nothing is marked finished (here the file-size limit stands in for the full disk).
TEST(Cli, AFullDiskWhileTheFurnitureCacheIsBuiltFinishesNothing) {
  if (toponav::test::real_furniture_catalogue().empty())
    GTEST_SKIP() << "Debian's furniture catalogue missing (its textures are what the limit catches)";
  const fs::path dir = scratch("furniture_cache_full_disk");
  fs::create_directories(dir);
  const std::string cmd = "bash -c \"trap '' XFSZ; ulimit -f 100; exec " + std::string(TOPONAV_BINARY) +
                          " furniture-cache --catalogue " + toponav::test::real_furniture_catalogue().string() + " --out " +
                          (dir / "cache").string() + "\" > /dev/null 2> " + (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream f(dir / "err.txt");
  const std::string err((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(lines(err), 1) << err;
  EXPECT_NE(err.find("cannot write: File too large"), std::string::npos) << err;
  EXPECT_EQ(err.find("skipping"), std::string::npos) << err;
  for (const auto& e : fs::recursive_directory_iterator(dir / "cache"))
    EXPECT_NE(e.path().filename(), "index.json") << "a cache marked finished: " << e.path();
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
  for (const char* h : {"nan", "inf", "-inf"}) {  // used to abort inside Embree
    const CliRun r = run("pano " + b.string() + " --viewpoint " + vp + " --heading " + h + " --out " + png.string() + ".3.png");
    EXPECT_NE(r.code, 0) << h;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--heading"), std::string::npos) << r.err;
  }
  EXPECT_NE(run("pano " + b.string() + " --viewpoint " + vp + " --elevation nan --out " + png.string() + ".3.png").code, 0);
  EXPECT_FALSE(fs::exists(png.string() + ".3.png"));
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
  // what the README's main job renders beside the trace is the demo's too (a rerun takes it)
  const CliRun frames = run("render --trace " + (dir / "demo" / "0_0" / "trace.json").string() + " --step 0 --out " +
                            (dir / "demo" / "0_0" / "frames").string() + " --video " + (dir / "demo" / "0_0" / "episode.mp4").string());
  ASSERT_EQ(frames.code, 0) << frames.err;
  // another toponav reading the test set (an eval on out/buildings/test) does not stop the demo,
  // which only reuses that set (it used to claim and probe all of out/)
  const int reader = ::open(fs::directory_iterator(dir / "buildings" / "test")->path().c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(reader, 0);
  ASSERT_EQ(::flock(reader, LOCK_SH | LOCK_NB), 0);
  const CliRun second = run("demo --out " + dir.string());
  ::close(reader);
  EXPECT_EQ(second.code, 0) << second.err;
  EXPECT_NE(second.err.find("another version of the generator"), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("to regenerate\n"), std::string::npos) << second.err;  // one line, saying what to do
}

// "Outputs are the user's" (DESIGN.md): --out DIR/ is --out DIR, the path is checked before any
// work, toponav replaces only what it wrote itself, and refuses other files in one line unless --force.
namespace {

/// Toponav temp or staging names directly in `dir`: a failed or refused run leaves none.
using toponav::test::leftovers;

std::string text_of(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

void expect_refused(const CliRun& r, const std::string& what) {
  EXPECT_NE(r.code, 0) << what;
  EXPECT_EQ(lines(r.err), 1) << what << ": " << r.err;
}

/// One generated building and three episodes on it, made through the CLI in a folder of the
/// test's own (ctest runs tests as parallel processes).
struct OutWorld {
  fs::path root, buildings, episodes;
  explicit OutWorld(const std::string& name)
      : root(scratch(name)), buildings(root / "buildings"), episodes(root / "episodes.json") {
    fs::create_directories(root);
    EXPECT_EQ(run("gen --split test --count 1 --seed 5 --quiet --out " + buildings.string()).code, 0);
    EXPECT_EQ(run("episodes --buildings " + buildings.string() + " --count 3 --seed 0 --out " + episodes.string()).code, 0);
  }
  std::string eval(const fs::path& out, const std::string& extra = "") const {
    return "eval --buildings " + buildings.string() + " --episodes " + episodes.string() +
           " --agent random --quiet --out " + out.string() + extra;
  }
};

}  // namespace

TEST(CliOutputs, EvalReplacesOnlyItsOwnResults) {
  const OutWorld w("eval_outputs");
  // A trailing slash names the same folder (it used to fail after all the work).
  const CliRun first = run(w.eval(w.root.string() + "/res/"));
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string metrics = text_of(w.root / "res" / "metrics.json");
  ASSERT_FALSE(metrics.empty());
  // Its own earlier output is replaced, with the same bytes.
  ASSERT_EQ(run(w.eval(w.root / "res")).code, 0);
  EXPECT_EQ(text_of(w.root / "res" / "metrics.json"), metrics);

  // A folder holding other runs is not eval's output: refused, and nothing in it deleted.
  fs::create_directories(w.root / "results");
  fs::copy(w.root / "res", w.root / "results" / "gpm", fs::copy_options::recursive);
  fs::copy(w.root / "res", w.root / "results" / "oracle", fs::copy_options::recursive);
  CliRun r = run(w.eval(w.root / "results"));
  expect_refused(r, "results/ holding runs");
  EXPECT_NE(r.err.find((w.root / "results").string() + ": exists and holds files toponav did not write (gpm/, oracle/)"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(text_of(w.root / "results" / "gpm" / "metrics.json"), metrics);
  EXPECT_EQ(text_of(w.root / "results" / "oracle" / "metrics.json"), metrics);

  // An existing regular file is not turned into a folder.
  std::ofstream(w.root / "a_file") << "keep me";
  expect_refused(run(w.eval(w.root / "a_file")), "--out onto a file");
  EXPECT_EQ(text_of(w.root / "a_file"), "keep me");

  // A path under a regular file: refused before any work (enforced even for root).
  r = run(w.eval(w.root / "a_file" / "res"));
  expect_refused(r, "--out under a file");
  EXPECT_NE(r.err.find("is a file"), std::string::npos) << r.err;

  // --force: the user gives the folder's other files up.
  fs::create_directories(w.root / "mine");
  std::ofstream(w.root / "mine" / "notes.txt") << "mine";
  expect_refused(run(w.eval(w.root / "mine")), "folder with notes.txt");
  EXPECT_TRUE(fs::exists(w.root / "mine" / "notes.txt"));
  ASSERT_EQ(run(w.eval(w.root / "mine", " --force")).code, 0);
  EXPECT_FALSE(fs::exists(w.root / "mine" / "notes.txt"));
  EXPECT_EQ(text_of(w.root / "mine" / "metrics.json"), metrics);

  // A missing parent is made.
  ASSERT_EQ(run(w.eval(w.root / "new" / "deeper" / "res")).code, 0);
  EXPECT_TRUE(fs::exists(w.root / "new" / "deeper" / "res" / "metrics.json"));
  EXPECT_EQ(leftovers(w.root), 0);
  EXPECT_EQ(leftovers(w.root / "results"), 0);
}

TEST(CliOutputs, ReadOnlyParentIsRefusedBeforeAnyWork) {
  if (::geteuid() == 0)
    GTEST_SKIP() << "running as root: folder permissions are not enforced (Reliability.UnreadableInputsAndReadOnlyOutputsNameTheFileAndTheReason "
                    "runs gen into a read-only folder as nobody; EvalReplacesOnlyItsOwnResults covers a parent that is a file)";
  const fs::path dir = scratch("read_only");
  fs::create_directories(dir / "locked");
  fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  const CliRun r = run("gen --split val --count 1 --quiet --out " + (dir / "locked" / "b").string());
  fs::permissions(dir / "locked", fs::perms::owner_all);
  expect_refused(r, "read-only parent");
  EXPECT_NE(r.err.find("cannot write in"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir / "locked"));
}

TEST(CliOutputs, RenderFramesReplaceOnlyFrames) {
  const OutWorld w("render_outputs");
  ASSERT_EQ(run(w.eval(w.root / "res")).code, 0);
  fs::path trace;
  for (const auto& e : fs::directory_iterator(w.root / "res" / "traces")) trace = e.path();
  ASSERT_FALSE(trace.empty());
  const std::string render = "render --trace " + trace.string() + " --step 0 --out ";
  // The README's form: --out frames/
  CliRun r = run(render + w.root.string() + "/frames/");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(w.root / "frames" / "frame_0000.png"));
  ASSERT_EQ(run(render + (w.root / "frames").string()).code, 0);  // its own frames: replaced
  EXPECT_TRUE(fs::exists(w.root / "frames" / "frame_0000.png"));

  fs::create_directories(w.root / "scratch");
  std::ofstream(w.root / "scratch" / "notes.txt") << "mine";
  r = run(render + (w.root / "scratch").string());
  expect_refused(r, "render into a folder with notes.txt");
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(text_of(w.root / "scratch" / "notes.txt"), "mine");

  // A video inside the frames folder would be lost when the folder is replaced.
  expect_refused(run("render --trace " + trace.string() + " --out " + (w.root / "frames").string() + " --video " +
                     (w.root / "frames" / "episode.mp4").string()),
                 "--video inside --out");
  // --results writes videos only.
  expect_refused(run("render --results " + (w.root / "res").string() + " --out " + (w.root / "scratch").string()),
                 "render --results into a folder with notes.txt");
  EXPECT_EQ(leftovers(w.root), 0);
}

TEST(CliOutputs, GenWritesBuildingFoldersOnly) {
  const fs::path dir = scratch("gen_outputs");
  ASSERT_EQ(run("gen --split val --count 1 --quiet --out " + dir.string() + "/").code, 0);  // trailing slash
  ASSERT_EQ(list_size(dir), 1u);
  ASSERT_EQ(run("gen --split val --count 1 --quiet --out " + dir.string()).code, 0);  // its own buildings
  std::ofstream(dir / "notes.txt") << "mine";
  const CliRun r = run("gen --split val --count 1 --quiet --out " + dir.string());
  expect_refused(r, "gen into a folder with notes.txt");
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(run("gen --split val --count 1 --quiet --force --out " + dir.string()).code, 0);
  EXPECT_EQ(leftovers(dir.parent_path()), 0);
}

TEST(CliOutputs, TrainReplacesOnlyItsOwnFiles) {
  const OutWorld w("train_outputs");
  const fs::path notes = w.root / "notes.tnw";
  std::ofstream(notes) << "my notes, not weights";
  const CliRun r = run("train markov --buildings " + w.buildings.string() + " --out " + notes.string());
  expect_refused(r, "train markov onto a user's file");
  EXPECT_NE(r.err.find(notes.string()), std::string::npos) << r.err;
  const CliRun v = run("train view --buildings " + w.buildings.string() + " --out " + notes.string());
  expect_refused(v, "train view onto a user's file");
  std::ifstream in(notes);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "my notes, not weights");
  // its own table is replaced
  const fs::path table = w.root / "markov.json";
  ASSERT_EQ(run("train markov --buildings " + w.buildings.string() + " --out " + table.string()).code, 0);
  EXPECT_EQ(run("train markov --buildings " + w.buildings.string() + " --out " + table.string()).code, 0);
}

TEST(CliOutputs, FileOutputsRefuseAFolder) {
  const OutWorld w("file_outputs");
  fs::path b;
  for (const auto& e : fs::directory_iterator(w.buildings)) b = e.path();
  fs::create_directories(w.root / "folder");
  const std::string folder = (w.root / "folder").string();
  expect_refused(run("map " + b.string() + " --out " + folder), "map onto a folder");
  expect_refused(run("pano " + b.string() + " --viewpoint x --out " + folder), "pano onto a folder");
  expect_refused(run("episodes --buildings " + w.buildings.string() + " --count 3 --out " + folder), "episodes onto a folder");
  expect_refused(run("stats --buildings " + w.buildings.string() + " --json " + folder), "stats --json onto a folder");
  expect_refused(run("train markov --buildings " + w.buildings.string() + " --out " + folder), "train onto a folder");
  expect_refused(run("map " + b.string() + " --out " + (w.root / "map.png").string() + "/"), "a file path ending in /");
  EXPECT_TRUE(fs::is_empty(w.root / "folder"));
  // A missing parent folder is made.
  ASSERT_EQ(run("map " + b.string() + " --out " + (w.root / "new" / "dir" / "map.png").string()).code, 0);
  EXPECT_TRUE(fs::exists(w.root / "new" / "dir" / "map.png"));
  EXPECT_EQ(leftovers(w.root), 0);
}

namespace {
std::string stdout_of(const std::string& args) {
  std::string out;
  FILE* p = ::popen((std::string(TOPONAV_BINARY) + " " + args + " 2>/dev/null").c_str(), "r");
  if (!p) return out;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  ::pclose(p);
  return out;
}
}  // namespace

TEST(Cli, ParsePrintsTheGoalAsJson) {
  const auto room = nlohmann::json::parse(stdout_of("parse \"Walk into the kitchen and stop by the sink\""));
  EXPECT_EQ(room["room"], "k");
  EXPECT_EQ(room["room_name"], "kitchen");
  EXPECT_EQ(room["instruction"], "Walk into the kitchen and stop by the sink");
  const auto obj = nlohmann::json::parse(stdout_of("parse \"Go to the bedroom upstairs and touch the pillow on the bed\""));
  EXPECT_EQ(obj["room"], "b");
  EXPECT_TRUE(obj["object"].is_string()) << obj.dump();
  const auto none = nlohmann::json::parse(stdout_of("parse \"wait here\""));
  EXPECT_TRUE(none["room"].is_null());
  EXPECT_TRUE(none["object"].is_null());
  const CliRun missing = run("parse");
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("instruction"), std::string::npos) << missing.err;
  // bytes that are not UTF-8 were a raw "[json.exception.type_error.316]"; now replaced (U+FFFD)
  const auto bad = nlohmann::json::parse(stdout_of("parse \"$(printf 'Walk into the kitchen \\377\\376')\""));
  EXPECT_EQ(bad["room"], "k");
  EXPECT_NE(bad["instruction"].get<std::string>().find("\xef\xbf\xbd"), std::string::npos) << bad.dump();
}

TEST(CliHostile, OutOfRangeNumbersAndFoldersGivenAsFilesAreOneLineErrorsNamingTheFile) {
  const fs::path dir = scratch("hostile");
  fs::create_directories(dir / "buildings");
  std::ofstream(dir / "big.json") << R"([{"scan": "x", "path_id": "p", "heading": 1e400}])";
  CliRun r = run("eval --buildings " + (dir / "buildings").string() + " --episodes " + (dir / "big.json").string() +
                 " --agent random --out " + (dir / "res").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((dir / "big.json").string() + ": malformed JSON: number overflow"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  r = run("eval --buildings " + (dir / "buildings").string() + " --episodes " + dir.string() + " --agent random --out " +
          (dir / "res").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(dir.string() + ": is a folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "res"));
  // a NaN learning rate is refused before any work
  r = run("train perception --buildings " + (dir / "buildings").string() + " --out " + (dir / "w.tnw").string() + " --lr nan");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--lr: 'nan' is not a finite number"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "w.tnw"));
  r = run("episodes --buildings " + (dir / "buildings").string() + " --count 2147483647 --out " + (dir / "e.json").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--count"), std::string::npos) << r.err;
}

// Every benchmark of `toponav bench` runs once with the shipped models: a benchmark that no
// longer fits a retrained file (a same-room net that compares colours, a view model that reads
// the finer map) aborts here instead of in the next person's measurement.
TEST(BenchCli, EveryBenchmarkRunsOnceWithTheShippedModels) {
  const CliRun r = toponav::test::run_toponav("bench_cli", "bench --benchmark_min_time=0.001");
  if (r.err.find("this build has no benchmarks") != std::string::npos) GTEST_SKIP() << "built without benchmarks";
  EXPECT_EQ(r.code, 0) << r.err;
}

// bench checks Google Benchmark's flags first (found by a hostile-input sweep: a negative
// repetition count aborted inside the library, a bad choice printed its usage and exited 0,
// "maybe" read as true, and --benchmark_out replaced a user's file or waited on a FIFO forever).
// Not a row of docs/reliability.md: builds without benchmarks (the sanitizer build) have no bench.
TEST(BenchCli, BadFlagsAreOneLineAndAUsersFileIsKept) {
  if (run("bench --benchmark_list_tests=true").err.find("this build has no benchmarks") != std::string::npos)
    GTEST_SKIP() << "built without benchmarks";
  for (const char* flag : {"--benchmark_repetitions=-3", "--benchmark_repetitions=0", "--benchmark_format=xml",
                           "--benchmark_time_unit=parsec", "--benchmark_list_tests=maybe", "--bogus",
                           "--benchmark_min_time=0.05s"}) {
    const CliRun r = run(std::string("bench ") + flag);
    EXPECT_EQ(r.code, 2) << flag << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind(std::string("toponav: ") + flag + ": ", 0), 0u) << r.err;
  }
  const fs::path dir = scratch("bench_out");
  fs::create_directories(dir);
  std::ofstream(dir / "notes.txt") << "mine";
  const CliRun r = run("bench --benchmark_filter=nothing --benchmark_out=" + (dir / "notes.txt").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("notes.txt: exists and is not a JSON file"), std::string::npos) << r.err;
  std::ifstream in(dir / "notes.txt");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), "mine");
}

// A flag the parser refuses exits 2 (docs/reliability.md), in one line that names the flag and
// gives a readable range (CLI::PositiveNumber printed "0.000000 to 17976931348623157…"), and a
// NaN share is refused rather than read as "use the default".
TEST(Cli, RefusedFlagsExitTwoInOneReadableLine) {
  for (const std::string& args : {std::string("eval --buildings x --episodes y --agent random --out z --max-steps 0"),
                                  std::string("eval --buildings x --episodes y --agent random --out z --top-k 0"),
                                  std::string("train predictor --buildings x --out y.tnw --nearest-share nan"),
                                  std::string("train predictor --buildings x --out y.tnw --soft-share nan"),
                                  std::string("eval --no-such-flag"),
                                  std::string("episodes --buildings x --count 1 --out e.json --seed -1"),  // was 2^64 - 1
                                  std::string("episodes --buildings x --count 1 --out e.json --seed ''"),  // was 0
                                  std::string("gen --split test --out g --seed 99999999999999999999")}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.find("1797693"), std::string::npos) << r.err;
  }
}

// A filesystem error that escapes a command reads "PATH: problem" like every other error, not
// the standard library's "filesystem error: status: …" (a symbolic link that points at itself).
TEST(Cli, FilesystemErrorsNameThePathInOneLine) {
  const fs::path dir = scratch("fs_error");
  fs::create_directories(dir);
  fs::remove(dir / "loop");
  fs::create_symlink("loop", dir / "loop");
  const CliRun r = run("info " + (dir / "loop").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.rfind("toponav: " + (dir / "loop").string() + ": ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// Whole numbers are decimal: CLI11 alone read "010" as octal 8 and "0x10" as 16, so `--seed 010`
// ran seed 8. A leading zero is dropped, any other base refused in one line.
TEST(CliHostile, WholeNumbersAreReadInDecimal) {
  const fs::path dir = scratch("decimal");
  ASSERT_EQ(run("gen --split test --count 1 --seed 5 --quiet --out " + (dir / "b").string()).code, 0);
  const std::string base = "episodes --buildings " + (dir / "b").string() + " --task area ";
  ASSERT_EQ(run(base + "--count 3 --seed 010 --out " + (dir / "zero.json").string()).code, 0);
  ASSERT_EQ(run(base + "--count 3 --seed 10 --out " + (dir / "ten.json").string()).code, 0);
  ASSERT_EQ(run(base + "--count 3 --seed 8 --out " + (dir / "eight.json").string()).code, 0);
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_TRUE(bytes(dir / "zero.json") == bytes(dir / "ten.json")) << "--seed 010 did not run seed 10";
  EXPECT_TRUE(bytes(dir / "zero.json") != bytes(dir / "eight.json")) << "--seed 010 ran seed 8 (octal)";
  const CliRun r = run(base + "--seed 10 --count 0x3 --out " + (dir / "hex.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("'0x3' is not a whole number in decimal digits"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "hex.json"));
}

// A reader's lock holds a descriptor per folder it read from: under `ulimit -n 64`, `stats` and
// `episodes` of the 61 train buildings failed with "cannot open". The locks now stay within an
// eighth of the limit, and the reads they guard go on.
TEST(CliHostile, ReaderLocksStayWithinALowDescriptorLimit) {
  const fs::path dir = scratch("fd_limit");
  ASSERT_EQ(run("gen --split test --count 40 --seed 5 --quiet --out " + (dir / "many").string()).code, 0);
  const std::string cmd = "bash -c \"ulimit -n 40; exec " + std::string(TOPONAV_BINARY) + " episodes --buildings " +
                          (dir / "many").string() + " --task area --count 5 --out " + (dir / "e.json").string() +
                          "\" >/dev/null 2>" + (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(dir / "err.txt");
  const std::string err((std::istreambuf_iterator<char>(in)), {});
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << err;
}

TEST(CliDefaults, EvalsViewEvidenceIsTheEnginesDefault) {
  // app/commands.h cannot include the engine's constant, so the two literals are held equal here
  EXPECT_EQ(toponav::app::EvalArgs{}.view_evidence, toponav::engine::kDefaultViewEvidence);
}
