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

}  // namespace toponav::test
