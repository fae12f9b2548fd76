#pragma once
// Runs the toponav binary for CLI tests: exit code and stderr, the stderr kept in a file per test
// (ctest runs tests as parallel processes) under TOPONAV_TEST_OUTPUT/<folder>/.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace toponav::test {

struct CliRun {
  int code;
  std::string err;
};

inline CliRun run_toponav(const std::string& folder, const std::string& args, const std::string& env = "") {
  const std::filesystem::path err_file = std::filesystem::path(TOPONAV_TEST_OUTPUT) / folder /
      (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".stderr");
  std::filesystem::create_directories(err_file.parent_path());
  const std::string cmd = env + " " + std::string(TOPONAV_BINARY) + " " + args + " >/dev/null 2>" + err_file.string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(err_file);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, std::string((std::istreambuf_iterator<char>(in)), {})};
}

/// Staging folders a command left in `dir` (".<name>.tmp…" entries): 0 after any run, failed or not.
inline int leftovers(const std::filesystem::path& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    n += name[0] == '.' && name.find(".tmp") != std::string::npos;
  }
  return n;
}

/// Debian's real furniture catalogue (what the shipped weights were trained on), or "" when it is
/// not installed.
inline std::filesystem::path real_furniture_catalogue() {
  const std::filesystem::path c = "/usr/share/sweethome3d/furniture";
  return std::filesystem::is_directory(c) ? c : std::filesystem::path();
}

/// Environment prefix for run_toponav: the real catalogue, with a furniture cache of the tests'
/// own in the build tree (never the user's).
inline std::string real_furniture_env() {
  return "TOPONAV_FURNITURE_CATALOGUE=" + real_furniture_catalogue().string() +
         " TOPONAV_FURNITURE_CACHE=" + (std::filesystem::path(TOPONAV_TEST_OUTPUT) / "real_furniture_cache").string();
}

}  // namespace toponav::test
