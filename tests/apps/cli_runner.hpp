#pragma once
// Runs the built `ekfslam` binary (EKFSLAM_BINARY) as a user would, capturing its exit code
// and everything it prints.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace ekfslam::test {

struct CliResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
};

inline CliResult run_cli(const std::string& args) {
  const std::string command = std::string(EKFSLAM_BINARY) + " " + args + " 2>&1";
  CliResult r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) {
    return r;
  }
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    r.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Skips the current test when ekfslam is built without loop closure (no ekf-fr-lc).
#define EKFSLAM_REQUIRE_LOOP_CLOSURE()                                                \
  if (!EKFSLAM_WITH_LOOP) {                                                           \
    GTEST_SKIP() << "ekfslam is built without loop closure (EKFSLAM_BUILD_LOOP=OFF)"; \
  }

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

}  // namespace ekfslam::test
