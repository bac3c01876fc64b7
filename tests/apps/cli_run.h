#pragma once
/// \file cli_run.h
/// Running the built `vfsd` binary from a test (VFSD_BINARY, set by tests/apps/CMakeLists.txt): its
/// exit code and its output, and a scratch folder per test process. Shared by the CLI test suites.

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

// Not in namespace vfsd: the CLI suites call the helper vfsd() and include no library headers.
namespace cli {

struct CliRun {
  int code = -1;
  std::string out;  ///< stdout + stderr
};

/// Runs `vfsd ARGS` through the shell (ARGS is shell syntax: quote specs with '?' or '&'). The code is
/// the exit status, or 128 + the signal number when a signal ended the process (as the shell says).
inline CliRun vfsd(const std::string& args) {
  const std::string cmd = std::string(VFSD_BINARY) + " " + args + " 2>&1";
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  for (size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return r;
}

/// A scratch folder named after `stem` and the process id, created once per process.
inline std::filesystem::path temp_dir(const std::string& stem) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / (stem + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

/// The scenarios shipped with the sources.
inline std::string scenario_dir() { return std::string(VFSD_SOURCE_DIR) + "/experiments/scenarios/"; }

}  // namespace cli
