#pragma once
// Where the tests find their files (set by tests/CMakeLists.txt).

#include <cstdlib>
#include <filesystem>
#include <string>

namespace posemls::test {

inline std::filesystem::path sourceDir() { return POSEMLS_SOURCE_DIR; }
inline std::filesystem::path dataDir() { return POSEMLS_TEST_DATA_DIR; }
inline std::filesystem::path sharedMesh(const std::string& name) {
  return std::filesystem::path(POSEMLS_SHARED_DIR) / "meshes" / name;
}
inline std::filesystem::path cliPath() { return POSEMLS_CLI; }

/// An empty folder `name` of the build tree for one test, under POSEMLS_SCRATCH_ROOT when
/// set (each GUI test process has its own: ctest runs them side by side).
inline std::filesystem::path scratchDir(const std::string& name) {
  const char* root = std::getenv("POSEMLS_SCRATCH_ROOT");
  auto dir = (root ? std::filesystem::path(root) : std::filesystem::path(POSEMLS_BINARY_DIR) / "test-output") / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace posemls::test
