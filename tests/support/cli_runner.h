#pragma once
// Runs posemls-cli as a child process and captures its exit code and output.

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <string>

#include "test_paths.h"

namespace posemls::test {

struct CliResult {
  int exitCode = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs `posemls-cli ARGS` through the shell (ARGS are passed as written).
inline CliResult runCli(const std::string& args) {
  std::string command = "'" + cliPath().string() + "' " + args + " 2>&1";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) result.output.append(buffer.data(), n);
  int status = pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace posemls::test
