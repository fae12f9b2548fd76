// docs/reliability.md's rows on episodes files, results folders, traces, weight files and type-Markov tables.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "models/weights_io.h"
#include "tests/app/cli_run.h"
#include "tests/app/reliability/fixture.h"

namespace toponav::test::reliability {

std::vector<Row> run_rows() {
  const Fixture& f = fixture();
  const std::string b = s(f.building);
  return {
      {"an episode whose goal no path reaches", "cannot be reached from start viewpoint",
       [=](const fs::path& D) {
         const fs::path c = f.copy_building(D);
         json j = json::parse(read(c / "connectivity.json"));
         for (auto& e : j)
           for (auto&& u : e["unobstructed"]) u = false;  // every viewpoint on its own
         write(c / "connectivity.json", j.dump());
         return eval_cmd(c.parent_path(), f.episodes, D);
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
      {"`eval-mapping` of a run whose trace is missing (it scored the others, exit 0)", "missing: outcomes.json lists entry",
       [=](const fs::path& D) {
         fs::copy(f.results, D / "r", fs::copy_options::recursive);
         fs::remove(*fs::directory_iterator(D / "r" / "traces"));
         return "eval-mapping --results " + s(D / "r") + " --out " + s(D / "out" / "m.json");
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
      {"episodes file: a path_id of \".\" (its trace and video were hidden files, which a rerun took for a user's)",
       "episode 0: instr_id \"._0\" starts with '.'",
       [=](const fs::path& D) {
         f.episodes_with(D / "e.json", "path_id", ".");
         return eval_cmd(f.buildings, D / "e.json", D);
       }},
      {"`diff A B` of runs of two different episodes files (it paired unrelated episodes by instr_id, exit 0)", "their entries of one instr_id are different episodes",
       [=](const fs::path& D) {
         const auto r = toponav::test::run_toponav("reliability", "episodes --buildings " + s(f.buildings) + " --task area --count 4 --seed 2 --out " + s(D / "e2.json"), env());
         EXPECT_EQ(r.code, 0) << r.err;
         const auto e = toponav::test::run_toponav("reliability", eval_cmd(f.buildings, D / "e2.json", D / "b"), env());
         EXPECT_EQ(e.code, 0) << e.err;
         return "diff " + s(f.results) + " " + s(D / "b" / "out");
       }},
      {"`eval-mapping` of a stopped run (it scored the entries finished so far, exit 0)", "a stopped eval run (its finished entries are under partial/)",
       [=](const fs::path& D) {
         // a run stopped after its entries finished, as eval leaves one: entries under partial/
         fs::copy(f.results, D / "res", fs::copy_options::recursive);
         fs::create_directories(D / "res" / "partial");
         for (const char* n : {"results.json", "outcomes.json", "metrics.json", "outcomes.csv", "metrics.csv"})
           fs::rename(D / "res" / n, D / "res" / "partial" / n);
         json run = json::parse(read(D / "res" / "run.json"));
         run["complete"] = false;
         write(D / "res" / "run.json", run.dump(1));
         return "eval-mapping --results " + s(D / "res") + " --out " + s(D / "out" / "m.json");
       }},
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
      {"episodes file: a start viewpoint that is excluded (read as an unreachable goal)", "is excluded from building",
       [=](const fs::path& D) {
         const fs::path c = f.copy_building(D);
         json conn = json::parse(read(c / "connectivity.json"));
         conn[0]["included"] = false;
         write(c / "connectivity.json", conn.dump());
         f.episodes_with(D / "e.json", "path", json::array({conn[0]["image_id"]}));
         return eval_cmd(c.parent_path(), D / "e.json", D);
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
}

}  // namespace toponav::test::reliability
