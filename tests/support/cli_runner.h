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

/// The JSON document of a `--json` run's output: from its first line that opens an object
/// (progress lines on stderr come first when the work took over a second, as under ASan).
inline std::string jsonPart(const std::string& output) {
  const std::size_t at = output.rfind('{', 0) == 0 ? 0 : output.find("\n{");
  return at == std::string::npos ? output : output.substr(at == 0 ? 0 : at + 1);
}

}  // namespace posemls::test
