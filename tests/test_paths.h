#pragma once
// Where the tests find their files (set by tests/CMakeLists.txt).

#include <filesystem>
#include <string>

namespace posemls::test {

inline std::filesystem::path sourceDir() { return POSEMLS_SOURCE_DIR; }
inline std::filesystem::path dataDir() { return POSEMLS_TEST_DATA_DIR; }
inline std::filesystem::path sharedMesh(const std::string& name) {
  return std::filesystem::path(POSEMLS_SHARED_DIR) / "meshes" / name;
}
inline std::filesystem::path cliPath() { return POSEMLS_CLI; }

/// A fresh empty folder under the build tree for one test's output files.
inline std::filesystem::path scratchDir(const std::string& name) {
  auto dir = std::filesystem::path(POSEMLS_BINARY_DIR) / "test-output" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace posemls::test
