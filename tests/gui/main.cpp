// The GUI tests' entry point: a QApplication round the GoogleTest run, with settings kept
// in the build tree so no test reads or changes the user's PoseMLS settings.

#include <gtest/gtest.h>

#include <QApplication>
#include <QSurfaceFormat>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "test_paths.h"
#include "viewport/mesh_renderer.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const auto config = std::filesystem::path(POSEMLS_BINARY_DIR) / "test-output" / "gui-settings";
  std::filesystem::remove_all(config);
  std::filesystem::create_directories(config);
  qputenv("XDG_CONFIG_HOME", QByteArray::fromStdString(config.string()));
  // Autosaves and recovery files too, per process: ctest runs suites side by side, and a
  // suite must never find another's recovery file (it would be offered at start-up).
  const auto data = std::filesystem::path(POSEMLS_BINARY_DIR) / "test-output" / ("gui-data-" + std::to_string(getpid()));
  std::filesystem::remove_all(data);
  std::filesystem::create_directories(data);
  qputenv("XDG_DATA_HOME", QByteArray::fromStdString(data.string()));
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");

  QSurfaceFormat::setDefaultFormat(posemls::ui::MeshRenderer::surfaceFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("PoseMLS");
  QApplication::setApplicationName("PoseMLS");
  return RUN_ALL_TESTS();
}
