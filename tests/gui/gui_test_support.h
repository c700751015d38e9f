#pragma once
// Helpers of the GUI tests: small meshes, files written on the fly, OpenGL availability
// and image statistics.

#include <QColor>
#include <QGuiApplication>
#include <QImage>
#include <QOpenGLContext>
#include <QString>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "common/eigen_qt.h"
#include "posemls/mesh/mesh.h"
#include "test_paths.h"
#include "viewport/mesh_renderer.h"

namespace posemls::test {

/// A UV sphere of `rings` x `segments` quads (poles closed by fans), radius `radius` at `center`.
inline Mesh uvSphere(int rings, int segments, float radius = 1.0f, const Eigen::Vector3f& center = Eigen::Vector3f::Zero()) {
  Mesh mesh;
  const float pi = std::numbers::pi_v<float>;
  mesh.positions.push_back(center + Eigen::Vector3f(0, radius, 0));
  for (int r = 1; r < rings; ++r) {
    const float theta = pi * float(r) / float(rings);
    for (int s = 0; s < segments; ++s) {
      const float phi = 2.0f * pi * float(s) / float(segments);
      mesh.positions.push_back(
          center + radius * Eigen::Vector3f(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi)));
    }
  }
  mesh.positions.push_back(center - Eigen::Vector3f(0, radius, 0));
  const auto ring = [&](int r, int s) { return std::uint32_t(1 + (r - 1) * segments + (s % segments)); };
  const std::uint32_t south = std::uint32_t(mesh.positions.size() - 1);
  for (int s = 0; s < segments; ++s) {
    mesh.triangles.push_back({0, ring(1, s), ring(1, s + 1)});
    for (int r = 1; r + 1 < rings; ++r) {
      mesh.triangles.push_back({ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)});
      mesh.triangles.push_back({ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)});
    }
    mesh.triangles.push_back({ring(rings - 1, s), south, ring(rings - 1, s + 1)});
  }
  return mesh;
}

/// Writes `text` to `path` and returns the path as a QString.
inline QString writeTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return ui::toQString(path);
}

/// A one-triangle OBJ file.
inline std::string triangleObj() { return "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"; }

/// True when an OpenGL 3.3 context can be made on this platform (under
/// QT_QPA_PLATFORM=offscreen that needs an X display: run under xvfb-run).
inline bool openGlAvailable() {
  QOpenGLContext context;
  context.setFormat(ui::MeshRenderer::surfaceFormat());
  return context.create();
}

/// Stops the test with a clear reason when there is no OpenGL.
#define POSEMLS_REQUIRE_OPENGL()                                                               \
  do {                                                                                         \
    if (!::posemls::test::openGlAvailable()) {                                                 \
      FAIL() << "no OpenGL context on the '" << QGuiApplication::platformName().toStdString()  \
             << "' platform: run the GUI tests through ctest (xvfb-run) or with an X display"; \
    }                                                                                          \
  } while (0)

/// Largest difference of one channel between two colours, 0-255.
inline int colorDistance(QRgb a, QRgb b) {
  return std::max({std::abs(qRed(a) - qRed(b)), std::abs(qGreen(a) - qGreen(b)), std::abs(qBlue(a) - qBlue(b))});
}

}  // namespace posemls::test
