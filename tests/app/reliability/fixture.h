#pragma once
// What the rows of docs/reliability.md share: one generated building, its episodes, an eval run of
// them and a trace (built once per test process), and the Row each file of rows returns. The rows
// live by concern in rows_buildings.cpp (buildings and imports), rows_runs.cpp (episodes, results,
// traces, weights, tables) and rows_flags.cpp (flags and outputs); tests/app/test_reliability.cpp
// runs them in that order and numbers them so.
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace toponav::test::reliability {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read(const fs::path& f);
void write(const fs::path& f, const std::string& text);
inline std::string s(const fs::path& p) { return p.string(); }

/// The tests' own furniture catalogue, whether or not ctest runs the test: the fixture building,
/// and so the messages the table shows (line numbers, step counts), are the same everywhere.
std::string env();

/// One building, its episodes, an eval run of them and a trace: what the rows break.
struct Fixture {
  fs::path root = fs::path(TOPONAV_TEST_OUTPUT) / ("reliability_" + std::to_string(::getpid()));
  fs::path buildings = root / "buildings", episodes = root / "episodes.json", results = root / "results";
  fs::path building, trace;
  std::string viewpoint;  //!< a viewpoint of `building`

  Fixture();
  /// A copy of the building (to break) under `dir`/buildings/, with the same id.
  fs::path copy_building(const fs::path& dir) const;
  /// A copy of the building under D whose JSON file `name` `edit` changed; returns `info` of it.
  std::string info_with(const fs::path& D, const std::string& name, const std::function<void(json&)>& edit) const;
  /// A copy of `results` at `dir` as eval leaves a stopped run: run.json not complete, the
  /// finished entries under partial/.
  void stopped_run(const fs::path& dir) const;
  /// `episodes` with entry 0's field `key` set to `value`, written to `file`.
  void episodes_with(const fs::path& file, const std::string& key, const json& value, size_t entry = 0) const;
};

/// The process's one fixture, built on first use.
Fixture& fixture();

/// One row of the table.
struct Row {
  std::string input;   //!< what is wrong, as the table says it
  std::string expect;  //!< the part of the one-line message the row pins ({D} = the row's folder)
  /// Makes the hostile input under the row's folder D and returns the command's arguments;
  /// everything the command may write goes under D/out (checked absent afterwards).
  std::function<std::string(const fs::path& D)> setup;
  std::string keep = "";  //!< a file under D that must keep its bytes ("" = none)
};

/// `eval` of `episodes` on `buildings` by `agent`, writing to D/out.
std::string eval_cmd(const fs::path& buildings, const fs::path& episodes, const fs::path& D, const std::string& agent = "G*,P*,M");

std::vector<Row> building_rows();  //!< building.json, connectivity, labels, meshes, import-mp3d, import-mesh
std::vector<Row> run_rows();       //!< episodes files, results, traces, weight files, type-Markov tables
std::vector<Row> flag_rows();      //!< flags, and outputs onto what is already there

}  // namespace toponav::test::reliability
