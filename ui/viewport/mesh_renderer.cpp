#include "viewport/mesh_renderer.h"

#include <QOpenGLContext>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/eigen_qt.h"
#include "posemls/base/errors.h"
#include "viewport/camera.h"
#include "viewport/gl_program.h"
#include "viewport/mesh_shaders.h"

namespace posemls::ui {

namespace {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "vertex arrays are uploaded as packed float triples");
static_assert(sizeof(Triangle) == 3 * sizeof(std::uint32_t), "triangles are uploaded as packed index triples");

Eigen::Vector3f srgb(float r, float g, float b) { return {r, g, b}; }

}  // namespace

int MeshRenderer::samples_ = 4;

void MeshRenderer::setSamples(int samples) { samples_ = std::max(0, samples); }

QSurfaceFormat MeshRenderer::surfaceFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(samples_);
  return format;
}

MeshRenderer::MeshRenderer() = default;
MeshRenderer::~MeshRenderer() = default;

void MeshRenderer::initialize() {
  if (initialized_) return;
  if (!QOpenGLContext::currentContext()) throw Error("OpenGL: no current context to initialise the renderer in");
  initializeOpenGLFunctions();
  glVersion_ = QString::fromLatin1(reinterpret_cast<const char*>(glGetString(GL_VERSION)));
  glRenderer_ = QString::fromLatin1(reinterpret_cast<const char*>(glGetString(GL_RENDERER)));

  backgroundProgram_ = buildGlProgram("background", shaders::kBackgroundVertex, nullptr, shaders::kBackgroundFragment);
  meshProgram_ = buildGlProgram("mesh", shaders::kMeshVertexSolid, nullptr, shaders::kMeshFragment);
  wireProgram_ = buildGlProgram("wireframe mesh", shaders::kMeshVertex, shaders::kMeshGeometry, shaders::kMeshFragment);
  groundProgram_ = buildGlProgram("ground", shaders::kGroundVertex, nullptr, shaders::kGroundFragment);

  if (!emptyVao_.create()) throw Error("OpenGL: cannot create a vertex array object");
  for (MeshBuffers& mesh : slots_) createBuffers(mesh);

  ghosts_.initialize();
  initialized_ = true;
}

void MeshRenderer::createBuffers(MeshBuffers& mesh) {
  if (!mesh.vao.create()) throw Error("OpenGL: cannot create a vertex array object");
  mesh.positions.create();
  mesh.positions.setUsagePattern(QOpenGLBuffer::DynamicDraw);
  mesh.normals.create();
  mesh.normals.setUsagePattern(QOpenGLBuffer::DynamicDraw);
  mesh.indices.create();
  mesh.indices.setUsagePattern(QOpenGLBuffer::StaticDraw);
  mesh.influence.create();
  mesh.influence.setUsagePattern(QOpenGLBuffer::DynamicDraw);

  mesh.vao.bind();
  mesh.positions.bind();
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  mesh.normals.bind();
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  mesh.influence.bind();
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, 0, nullptr);  // enabled only while an influence is shown
  mesh.indices.bind();                                          // recorded in the VAO; not released while it is bound
  mesh.vao.release();
  mesh.influence.release();
  mesh.vertexCount = mesh.indexCount = mesh.influenceCount = 0;
}

void MeshRenderer::destroyBuffers(MeshBuffers& mesh) {
  mesh.vao.destroy();
  mesh.positions.destroy();
  mesh.normals.destroy();
  mesh.indices.destroy();
  mesh.influence.destroy();
  mesh.vertexCount = mesh.indexCount = mesh.influenceCount = 0;
}

void MeshRenderer::release() {
  backgroundProgram_.reset();
  meshProgram_.reset();
  wireProgram_.reset();
  groundProgram_.reset();
  emptyVao_.destroy();
  for (MeshBuffers& mesh : slots_) destroyBuffers(mesh);
  ghosts_.release();
  initialized_ = false;
}

void MeshRenderer::setMesh(const std::vector<Eigen::Vector3f>& positions, const std::vector<Eigen::Vector3f>& normals,
                           const std::vector<Triangle>& triangles, bool placeGround) {
  if (!initialized_) throw Error("OpenGL: setMesh before the renderer was initialised");
  if (normals.size() != positions.size()) {
    throw Error("renderer: " + std::to_string(normals.size()) + " normals for " + std::to_string(positions.size()) +
                " positions");
  }
  const auto bytes = [](const auto& v) { return int(v.size() * sizeof(v[0])); };
  MeshBuffers& mesh = current();
  mesh.positions.bind();
  mesh.positions.allocate(positions.data(), bytes(positions));
  mesh.normals.bind();
  mesh.normals.allocate(normals.data(), bytes(normals));
  mesh.normals.release();
  mesh.vao.bind();  // the index buffer is VAO state
  mesh.indices.bind();
  mesh.indices.allocate(triangles.data(), bytes(triangles));
  mesh.vao.release();
  mesh.vertexCount = positions.size();
  mesh.indexCount = 3 * triangles.size();
  mesh.influenceCount = 0;
  if (!placeGround) return;

  // The ground: under the lowest point, round the centre, sized to the mesh.
  const BoundingBox box = boundingBox(positions);
  if (positions.empty()) {
    shadowRadii_.setZero();
    return;
  }
  const float radius = std::max(0.5f * box.diagonal(), 1e-6f);
  groundCenter_ = {box.center().x(), box.min.y(), box.center().z()};
  groundHalfSize_ = OrbitCamera::kGroundExtent * radius;
  gridSpacing_ = std::pow(10.0f, std::floor(std::log10(0.5f * radius)));
  // The contact shadow covers what rests on the ground: the points in its lowest slice.
  const float height = box.max.y() - box.min.y();
  Eigen::Vector2f lo = Eigen::Vector2f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const auto& p : positions) {
    if (p.y() <= box.min.y() + 0.04f * height) {
      const Eigen::Vector2f xz(p.x(), p.z());
      lo = lo.cwiseMin(xz);
      hi = hi.cwiseMax(xz);
    }
  }
  shadowCenter_ = 0.5f * (lo + hi);
  shadowRadii_ = (0.5f * (hi - lo) * 1.35f).cwiseMax(Eigen::Vector2f::Constant(0.12f * radius));
}

void MeshRenderer::setPositions(const std::vector<Eigen::Vector3f>& positions, const std::vector<Eigen::Vector3f>& normals) {
  MeshBuffers& mesh = current();
  if (positions.size() != mesh.vertexCount || normals.size() != mesh.vertexCount) {
    throw Error("renderer: " + std::to_string(positions.size()) + " positions and " + std::to_string(normals.size()) +
                " normals streamed, the mesh has " + std::to_string(mesh.vertexCount) + " vertices");
  }
  if (mesh.vertexCount == 0) return;
  const int bytes = int(mesh.vertexCount * sizeof(Eigen::Vector3f));
  mesh.positions.bind();
  mesh.positions.write(0, positions.data(), bytes);  // glBufferSubData
  mesh.normals.bind();
  mesh.normals.write(0, normals.data(), bytes);
  mesh.normals.release();
}

void MeshRenderer::setInfluence(const std::vector<float>& values) {
  if (!initialized_) throw Error("OpenGL: setInfluence before the renderer was initialised");
  MeshBuffers& mesh = current();
  if (!values.empty() && values.size() != mesh.vertexCount) {
    throw Error("renderer: " + std::to_string(values.size()) + " influence values for " + std::to_string(mesh.vertexCount) +
                " vertices");
  }
  mesh.influenceCount = values.size();
  if (values.empty()) return;
  mesh.influence.bind();
  mesh.influence.allocate(values.data(), int(values.size() * sizeof(float)));
  mesh.influence.release();
}

void MeshRenderer::render(const OrbitCamera& camera, QSize pixelSize, const RenderOptions& options) {
  if (!initialized_) throw Error("OpenGL: render before the renderer was initialised");
  glViewport(0, 0, pixelSize.width(), pixelSize.height());
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClearDepthf(1.0f);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  drawBackground();
  if (current().indexCount > 0) {
    drawMesh(camera, pixelSize, options);
    ghosts_.draw(camera, pixelSize);
    if (options.ground) drawGround(camera, pixelSize);
  }
}

void MeshRenderer::drawBackground() {
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  backgroundProgram_->bind();
  backgroundProgram_->setUniformValue("uTop", toQt(srgb(0.40f, 0.42f, 0.45f)));
  backgroundProgram_->setUniformValue("uBottom", toQt(srgb(0.15f, 0.16f, 0.18f)));
  emptyVao_.bind();
  glDrawArrays(GL_TRIANGLES, 0, 3);
  emptyVao_.release();
  backgroundProgram_->release();
}

void MeshRenderer::drawMesh(const OrbitCamera& camera, QSize pixelSize, const RenderOptions& options) {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  const float aspect = float(pixelSize.width()) / float(std::max(pixelSize.height(), 1));
  const Eigen::Matrix4f view = camera.viewMatrix();
  QOpenGLShaderProgram& program = options.wireframe ? *wireProgram_ : *meshProgram_;
  program.bind();
  program.setUniformValue("uView", toQt(view));
  program.setUniformValue("uProjection", toQt(camera.projectionMatrix(aspect)));
  program.setUniformValue("uViewportSize", QVector2D(float(pixelSize.width()), float(pixelSize.height())));
  program.setUniformValue("uUpView", toQt(Eigen::Vector3f(view.block<3, 3>(0, 0) * Eigen::Vector3f::UnitY())));
  program.setUniformValue("uAlbedo", toQt(srgb(0.74f, 0.70f, 0.65f)));
  program.setUniformValue("uWireframe", options.wireframe);
  program.setUniformValue("uWireColor", toQt(srgb(0.16f, 0.17f, 0.20f)));
  MeshBuffers& mesh = current();
  const bool influence = options.influence && mesh.influenceCount == mesh.vertexCount && mesh.vertexCount > 0;
  program.setUniformValue("uInfluence", influence);
  mesh.vao.bind();
  if (influence) {
    glEnableVertexAttribArray(2);
  } else {
    glDisableVertexAttribArray(2);
    glVertexAttrib1f(2, 0.0f);
  }
  glDrawElements(GL_TRIANGLES, GLsizei(mesh.indexCount), GL_UNSIGNED_INT, nullptr);
  mesh.vao.release();
  program.release();
}

void MeshRenderer::drawGround(const OrbitCamera& camera, QSize pixelSize) {
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  const float aspect = float(pixelSize.width()) / float(std::max(pixelSize.height(), 1));
  groundProgram_->bind();
  groundProgram_->setUniformValue("uViewProjection",
                                  toQt(Eigen::Matrix4f(camera.projectionMatrix(aspect) * camera.viewMatrix())));
  groundProgram_->setUniformValue("uCenter", toQt(groundCenter_));
  groundProgram_->setUniformValue("uHalfSize", groundHalfSize_);
  groundProgram_->setUniformValue("uSpacing", gridSpacing_);
  groundProgram_->setUniformValue("uShadowCenter", toQt(shadowCenter_));
  groundProgram_->setUniformValue("uShadowRadii", toQt(shadowRadii_));
  emptyVao_.bind();
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  emptyVao_.release();
  groundProgram_->release();
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
}

}  // namespace posemls::ui
