// The GUI tests' entry point: a QApplication round the GoogleTest run, with settings and
// data kept in the build tree, per process (ctest runs tests side by side), so no test
// reads or changes the user's PoseMLS settings or another test's.

#include <gtest/gtest.h>

#include <unistd.h>
#include <QApplication>
#include <QSurfaceFormat>
#include <filesystem>
#include <string>

#include "test_paths.h"
#include "viewport/mesh_renderer.h"

namespace {

/// A folder of the build tree for this process alone, removed again at exit unless `keep`.
struct ProcessFolder {
  std::filesystem::path path;
  bool keep = false;
  explicit ProcessFolder(const std::string& name)
      : path(std::filesystem::path(POSEMLS_BINARY_DIR) / "test-output" / (name + "-" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ProcessFolder() {
    std::error_code ignored;
    if (!keep) std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();  // listing needs no window system
  const ProcessFolder config("gui-settings");
  qputenv("XDG_CONFIG_HOME", QByteArray::fromStdString(config.path.string()));
  // Autosaves and recovery files too: a test must never find another's recovery file (it
  // would be offered at start-up).
  const ProcessFolder data("gui-data");
  qputenv("XDG_DATA_HOME", QByteArray::fromStdString(data.path.string()));
  // The tests' own files (test::scratchDir), kept when a test failed, to look at.
  ProcessFolder scratch("gui-" + qEnvironmentVariable("QT_QPA_PLATFORM", "offscreen").toStdString());
  qputenv("POSEMLS_SCRATCH_ROOT", QByteArray::fromStdString(scratch.path.string()));
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");

  QSurfaceFormat::setDefaultFormat(posemls::ui::MeshRenderer::surfaceFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("PoseMLS");
  QApplication::setApplicationName("PoseMLS");
  const int result = RUN_ALL_TESTS();
  scratch.keep = result != 0;
  return result;
}
