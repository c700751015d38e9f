#pragma once
// Draws onion-skin ghosts: copies of the mesh posed at other frames, flat-lit in a tint
// and translucent, depth-tested against what is drawn already but not writing depth (so
// the current mesh stays in front where it is in front, and ghosts never hide each
// other). A ghost's topology is its own: today the full mesh, later a display proxy.
// Every call needs the owner's OpenGL context current. MeshRenderer owns one and draws
// it right after the mesh.

#include <Eigen/Core>
#include <QOpenGLBuffer>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <QSize>
#include <memory>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls::ui {

class OrbitCamera;

/// One ghost to draw: positions and normals for the topology given to setTriangles(), an
/// sRGB tint and an opacity in (0, 1].
struct GhostMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  Eigen::Vector3f tint = Eigen::Vector3f(0.3f, 0.55f, 1.0f);
  float opacity = 0.35f;
};

class GhostRenderer : protected QOpenGLExtraFunctions {
 public:
  GhostRenderer();
  ~GhostRenderer();
  GhostRenderer(const GhostRenderer&) = delete;
  GhostRenderer& operator=(const GhostRenderer&) = delete;

  void initialize();
  bool isInitialized() const { return initialized_; }
  void release();

  /// The ghosts' shared topology. Clears the ghosts.
  void setTriangles(const std::vector<Triangle>& triangles);
  /// Replaces the ghosts (each as many positions as the topology's vertices; others are
  /// skipped). An empty list draws nothing.
  void setGhosts(const std::vector<GhostMesh>& ghosts);
  std::size_t ghostCount() const { return ghosts_.size(); }

  /// Draws the ghosts into the bound framebuffer (blending; the depth buffer is read only).
  void draw(const OrbitCamera& camera, QSize pixelSize);

 private:
  struct Buffers {
    QOpenGLBuffer positions{QOpenGLBuffer::VertexBuffer};
    QOpenGLBuffer normals{QOpenGLBuffer::VertexBuffer};
    Eigen::Vector3f tint;
    float opacity = 0.0f;
  };

  bool initialized_ = false;
  std::unique_ptr<QOpenGLShaderProgram> program_;
  QOpenGLVertexArrayObject vao_;
  QOpenGLBuffer indexBuffer_{QOpenGLBuffer::IndexBuffer};
  std::size_t indexCount_ = 0;
  std::uint32_t maxIndex_ = 0;
  std::vector<std::unique_ptr<Buffers>> ghosts_;
};

}  // namespace posemls::ui
