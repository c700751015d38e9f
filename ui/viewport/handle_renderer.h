#pragma once
// Draws an OverlayScene over the mesh with OpenGL 3.3 core: translucent, softly shaded
// handle shapes (seen through the mesh, X-ray style, far to near), then lines and round
// points on top. Separate from MeshRenderer; shares its context. Every call needs that
// context current.

#include <QOpenGLBuffer>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <QSize>
#include <memory>

#include "viewport/overlay_scene.h"

namespace posemls::ui {

class OrbitCamera;

class HandleRenderer : protected QOpenGLExtraFunctions {
 public:
  HandleRenderer();
  ~HandleRenderer();
  HandleRenderer(const HandleRenderer&) = delete;
  HandleRenderer& operator=(const HandleRenderer&) = delete;

  /// Compiles the shaders and makes the unit sphere in the current context. Throws
  /// posemls::Error as MeshRenderer::initialize().
  void initialize();
  bool isInitialized() const { return initialized_; }
  /// Frees every GL object (the context must be current). Safe to call twice.
  void release();

  /// Draws `scene` into the bound framebuffer over what is there (no clear).
  void render(const OrbitCamera& camera, QSize pixelSize, const OverlayScene& scene);

 private:
  void drawSolids(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, const OverlayScene& scene);
  void drawVertices(const Eigen::Matrix4f& viewProjection, const std::vector<OverlayVertex>& vertices, bool points,
                    float pointSize);

  bool initialized_ = false;
  std::unique_ptr<QOpenGLShaderProgram> solidProgram_;
  std::unique_ptr<QOpenGLShaderProgram> lineProgram_;
  QOpenGLVertexArrayObject sphereVao_;
  QOpenGLVertexArrayObject lineVao_;
  QOpenGLBuffer sphereBuffer_{QOpenGLBuffer::VertexBuffer};
  QOpenGLBuffer sphereIndices_{QOpenGLBuffer::IndexBuffer};
  QOpenGLBuffer lineBuffer_{QOpenGLBuffer::VertexBuffer};
  int sphereIndexCount_ = 0;
};

}  // namespace posemls::ui
