#pragma once
// Runs the Khronos glTF validator (npm gltf-validator, installed into tools/ by
// scripts/setup.sh) on a file: tools/validate-gltf.js prints the issue counts as JSON.

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "test_paths.h"

namespace posemls::test {

struct ValidatorResult {
  int exitCode = -1;   ///< 0: no errors and no warnings; 1: some; 2: the validator failed to run
  std::string report;  ///< its JSON summary (or error text)
};

inline ValidatorResult validateGltf(const std::filesystem::path& file) {
  const std::string command = "node '" + (sourceDir() / "tools" / "validate-gltf.js").string() + "' '" + file.string() + "' 2>&1";
  ValidatorResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) result.report.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace posemls::test

/// Asserts that the validator finds no error and no warning in `file`.
#define EXPECT_VALID_GLTF(file)                                                 \
  do {                                                                          \
    const auto validation_ = ::posemls::test::validateGltf(file);               \
    EXPECT_EQ(validation_.exitCode, 0) << (file) << "\n" << validation_.report; \
  } while (0)
