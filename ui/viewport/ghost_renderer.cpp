#include "viewport/ghost_renderer.h"

#include <QOpenGLContext>
#include <algorithm>

#include "common/eigen_qt.h"
#include "posemls/base/errors.h"
#include "viewport/camera.h"
#include "viewport/gl_program.h"

namespace posemls::ui {

namespace {

constexpr const char* kGhostVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uView;
uniform mat4 uProjection;
out vec3 vViewNormal;
void main() {
  vViewNormal = mat3(uView) * aNormal;
  gl_Position = uProjection * uView * vec4(aPosition, 1.0);
}
)";

// Two-sided, lit from the eye: a ghost reads as a shape, not as a flat stain.
constexpr const char* kGhostFragment = R"(
in vec3 vViewNormal;
out vec4 fragColor;
uniform vec3 uTint;      // sRGB
uniform float uOpacity;
void main() {
  float facing = abs(normalize(vViewNormal).z);
  vec3 c = srgbToLinear(uTint) * (0.45 + 0.55 * facing);
  fragColor = vec4(linearToSrgb(c), uOpacity);
}
)";

}  // namespace

GhostRenderer::GhostRenderer() = default;
GhostRenderer::~GhostRenderer() = default;

void GhostRenderer::initialize() {
  if (initialized_) return;
  if (!QOpenGLContext::currentContext()) throw Error("OpenGL: no current context to initialise the ghost renderer in");
  initializeOpenGLFunctions();
  program_ = buildGlProgram("onion skin", kGhostVertex, nullptr, kGhostFragment);
  if (!vao_.create()) throw Error("OpenGL: cannot create a vertex array object");
  indexBuffer_.create();
  indexBuffer_.setUsagePattern(QOpenGLBuffer::StaticDraw);
  indexCount_ = 0;
  initialized_ = true;
}

void GhostRenderer::release() {
  program_.reset();
  ghosts_.clear();  // QOpenGLBuffer frees its buffer in the current context
  indexBuffer_.destroy();
  vao_.destroy();
  indexCount_ = 0;
  initialized_ = false;
}

void GhostRenderer::setTriangles(const std::vector<Triangle>& triangles) {
  if (!initialized_) throw Error("OpenGL: setTriangles before the ghost renderer was initialised");
  ghosts_.clear();
  vao_.bind();
  indexBuffer_.bind();
  indexBuffer_.allocate(triangles.data(), int(triangles.size() * sizeof(Triangle)));
  vao_.release();
  indexCount_ = 3 * triangles.size();
  maxIndex_ = 0;
  for (const Triangle& t : triangles) maxIndex_ = std::max({maxIndex_, t[0], t[1], t[2]});
}

void GhostRenderer::setGhosts(const std::vector<GhostMesh>& ghosts) {
  if (!initialized_) throw Error("OpenGL: setGhosts before the ghost renderer was initialised");
  ghosts_.clear();
  for (const GhostMesh& ghost : ghosts) {
    if (ghost.positions.size() != ghost.normals.size() || ghost.positions.size() <= maxIndex_) continue;
    auto buffers = std::make_unique<Buffers>();
    for (auto [buffer, data] : {std::pair{&buffers->positions, &ghost.positions}, std::pair{&buffers->normals, &ghost.normals}}) {
      buffer->create();
      buffer->setUsagePattern(QOpenGLBuffer::StaticDraw);
      buffer->bind();
      buffer->allocate(data->data(), int(data->size() * sizeof(Eigen::Vector3f)));
      buffer->release();
    }
    buffers->tint = ghost.tint;
    buffers->opacity = std::clamp(ghost.opacity, 0.0f, 1.0f);
    ghosts_.push_back(std::move(buffers));
  }
}

void GhostRenderer::draw(const OrbitCamera& camera, QSize pixelSize) {
  if (!initialized_ || ghosts_.empty() || indexCount_ == 0) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_FALSE);
  // Pushed a little behind the mesh: where a ghost lies on the body (a part that barely
  // moves between frames) the body wins every pixel, instead of the two fighting in
  // blotches; a ghost shows only where it stands out of the body.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 8.0f);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  const float aspect = float(pixelSize.width()) / float(std::max(pixelSize.height(), 1));
  program_->bind();
  program_->setUniformValue("uView", toQt(camera.viewMatrix()));
  program_->setUniformValue("uProjection", toQt(camera.projectionMatrix(aspect)));
  vao_.bind();
  for (const auto& ghost : ghosts_) {
    program_->setUniformValue("uTint", toQt(ghost->tint));
    program_->setUniformValue("uOpacity", ghost->opacity);
    ghost->positions.bind();
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    ghost->normals.bind();
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glDrawElements(GL_TRIANGLES, GLsizei(indexCount_), GL_UNSIGNED_INT, nullptr);
  }
  vao_.release();
  program_->release();
  glDisable(GL_BLEND);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDepthMask(GL_TRUE);
}

}  // namespace posemls::ui
