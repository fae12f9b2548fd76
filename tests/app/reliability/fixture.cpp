#include "tests/app/reliability/fixture.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "tests/app/cli_run.h"

namespace toponav::test::reliability {

std::string read(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write(const fs::path& f, const std::string& text) {
  fs::create_directories(f.parent_path());
  std::ofstream(f, std::ios::binary) << text;
}

std::string env() {
  return "TOPONAV_FURNITURE_CATALOGUE=" + std::string(TOPONAV_TEST_FURNITURE_CATALOGUE) +
         " TOPONAV_FURNITURE_CACHE=" + std::string(TOPONAV_TEST_FURNITURE_CACHE);
}

Fixture::Fixture() {
  fs::remove_all(root);
  fs::create_directories(root);
  auto run = [&](const std::string& args) {
    const auto r = run_toponav("reliability", args, env());
    if (r.code != 0) ADD_FAILURE() << args << ": " << r.err;
  };
  run("gen --split test --count 1 --seed 3 --out " + s(buildings));
  building = fs::directory_iterator(buildings)->path();
  run("episodes --buildings " + s(buildings) + " --task area --count 4 --seed 1 --out " + s(episodes));
  run("eval --buildings " + s(buildings) + " --episodes " + s(episodes) + " --agent G*,P*,M --quiet --out " + s(results));
  trace = fs::directory_iterator(results / "traces")->path();
  viewpoint = json::parse(read(building / "connectivity.json"))[0]["image_id"].get<std::string>();
}

fs::path Fixture::copy_building(const fs::path& dir) const {
  const fs::path to = dir / "buildings" / building.filename();
  fs::create_directories(to.parent_path());
  fs::copy(building, to, fs::copy_options::recursive);
  return to;
}

std::string Fixture::info_with(const fs::path& D, const std::string& name, const std::function<void(json&)>& edit) const {
  const fs::path c = copy_building(D);
  json j = json::parse(read(c / name));
  edit(j);
  write(c / name, j.dump());
  return "info " + s(c);
}

void Fixture::stopped_run(const fs::path& dir) const {
  fs::create_directories(dir);
  fs::copy(results, dir, fs::copy_options::recursive);
  json run = json::parse(read(dir / "run.json"));
  run["complete"] = false;
  write(dir / "run.json", run.dump());
  fs::create_directories(dir / "partial");
  for (const char* n : {"results.json", "outcomes.json", "metrics.json"}) fs::rename(dir / n, dir / "partial" / n);
}

void Fixture::episodes_with(const fs::path& file, const std::string& key, const json& value, size_t entry) const {
  json e = json::parse(read(episodes));
  e[entry][key] = value;
  write(file, e.dump(1));
}

Fixture& fixture() {
  static Fixture f;
  return f;
}

std::string eval_cmd(const fs::path& buildings, const fs::path& episodes, const fs::path& D, const std::string& agent) {
  return "eval --buildings " + s(buildings) + " --episodes " + s(episodes) + " --agent " + agent + " --quiet --out " + s(D / "out");
}

}  // namespace toponav::test::reliability
