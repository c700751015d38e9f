#include "viewport/handle_renderer.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include "common/eigen_qt.h"
#include "posemls/base/errors.h"
#include "viewport/camera.h"
#include "viewport/gl_program.h"

namespace posemls::ui {

namespace {

constexpr const char* kSolidVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;  // on the unit sphere, so also its normal
uniform mat4 uModelView;
uniform mat3 uNormalMatrix;
uniform mat4 uProjection;
out vec3 vViewPosition;
out vec3 vViewNormal;
void main() {
  vec4 p = uModelView * vec4(aPosition, 1.0);
  vViewPosition = p.xyz;
  vViewNormal = uNormalMatrix * aPosition;
  gl_Position = uProjection * p;
}
)";

// Glassy: brighter and more opaque towards the silhouette, so the shape reads over the mesh.
constexpr const char* kSolidFragment = R"(
in vec3 vViewPosition;
in vec3 vViewNormal;
out vec4 fragColor;
uniform vec4 uColor;  // sRGB, alpha
void main() {
  vec3 n = normalize(vViewNormal);
  vec3 v = normalize(-vViewPosition);
  float facing = abs(dot(n, v));
  float rim = pow(1.0 - facing, 2.0);
  vec3 lit = srgbToLinear(uColor.rgb) * (0.35 + 0.75 * facing) + 0.12 * rim;
  fragColor = vec4(linearToSrgb(lit), clamp(uColor.a * (0.75 + 0.7 * rim), 0.0, 1.0));
}
)";

constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec4 aColor;
uniform mat4 uViewProjection;
uniform float uPointSize;
out vec4 vColor;
void main() {
  vColor = aColor;
  gl_Position = uViewProjection * vec4(aPosition, 1.0);
  gl_PointSize = uPointSize;
}
)";

constexpr const char* kLineFragment = R"(
in vec4 vColor;
out vec4 fragColor;
uniform bool uRound;  // points: a disc with a dark rim
void main() {
  vec4 c = vColor;
  if (uRound) {
    float r = length(gl_PointCoord - vec2(0.5)) * 2.0;
    if (r > 1.0) discard;
    c.rgb *= r > 0.7 ? 0.25 : 1.0;
  }
  fragColor = c;
}
)";

// A latitude-longitude unit sphere: positions (also the normals) and triangle indices.
void unitSphere(std::vector<float>& positions, std::vector<unsigned>& indices) {
  const int rings = 16, segments = 32;
  const float pi = std::numbers::pi_v<float>;
  for (int r = 0; r <= rings; ++r) {
    const float theta = pi * float(r) / float(rings);
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * pi * float(s) / float(segments);
      positions.insert(positions.end(), {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)});
    }
  }
  const auto at = [&](int r, int s) { return unsigned(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      // Counter-clockwise seen from outside.
      indices.insert(indices.end(), {at(r, s), at(r, s + 1), at(r + 1, s), at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
    }
  }
}

}  // namespace

HandleRenderer::HandleRenderer() = default;
HandleRenderer::~HandleRenderer() = default;

void HandleRenderer::initialize() {
  if (initialized_) return;
  initializeOpenGLFunctions();
  solidProgram_ = buildGlProgram("handle", kSolidVertex, nullptr, kSolidFragment);
  lineProgram_ = buildGlProgram("overlay line", kLineVertex, nullptr, kLineFragment);
  if (!sphereVao_.create() || !lineVao_.create()) throw Error("OpenGL: cannot create a vertex array object");

  std::vector<float> positions;
  std::vector<unsigned> indices;
  unitSphere(positions, indices);
  sphereVao_.bind();
  sphereBuffer_.create();
  sphereBuffer_.bind();
  sphereBuffer_.allocate(positions.data(), int(positions.size() * sizeof(float)));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  sphereIndices_.create();
  sphereIndices_.bind();
  sphereIndices_.allocate(indices.data(), int(indices.size() * sizeof(unsigned)));
  sphereVao_.release();
  sphereIndexCount_ = int(indices.size());

  lineVao_.bind();
  lineBuffer_.create();
  lineBuffer_.setUsagePattern(QOpenGLBuffer::StreamDraw);
  lineBuffer_.bind();
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), reinterpret_cast<void*>(3 * sizeof(float)));
  lineVao_.release();
  lineBuffer_.release();
  initialized_ = true;
}

void HandleRenderer::release() {
  solidProgram_.reset();
  lineProgram_.reset();
  sphereVao_.destroy();
  lineVao_.destroy();
  sphereBuffer_.destroy();
  sphereIndices_.destroy();
  lineBuffer_.destroy();
  initialized_ = false;
}

void HandleRenderer::render(const OrbitCamera& camera, QSize pixelSize, const OverlayScene& scene) {
  if (!initialized_) throw Error("OpenGL: overlay render before the renderer was initialised");
  if (scene.empty()) return;
  glViewport(0, 0, pixelSize.width(), pixelSize.height());
  const float aspect = float(pixelSize.width()) / float(std::max(pixelSize.height(), 1));
  const Eigen::Matrix4f view = camera.viewMatrix();
  const Eigen::Matrix4f projection = camera.projectionMatrix(aspect);
  // Seen through the mesh: no depth test; blended far to near.
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  drawSolids(view, projection, scene);
  const Eigen::Matrix4f viewProjection = projection * view;
  drawVertices(viewProjection, scene.lines, false, 1.0f);
  drawVertices(viewProjection, scene.points, true, scene.pointSize);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
}

void HandleRenderer::drawSolids(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, const OverlayScene& scene) {
  if (scene.solids.empty()) return;
  std::vector<std::size_t> order(scene.solids.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  const auto depth = [&](std::size_t i) { return (view * scene.solids[i].model.col(3)).z(); };  // more negative: farther
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth(a) < depth(b); });
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  solidProgram_->bind();
  solidProgram_->setUniformValue("uProjection", toQt(projection));
  sphereVao_.bind();
  for (std::size_t i : order) {
    const OverlaySolid& solid = scene.solids[i];
    const Eigen::Matrix4f modelView = view * solid.model;
    const Eigen::Matrix3f normal = modelView.block<3, 3>(0, 0).inverse().transpose();
    // A mirrored matrix turns the winding inside out.
    glFrontFace(modelView.block<3, 3>(0, 0).determinant() < 0.0f ? GL_CW : GL_CCW);
    solidProgram_->setUniformValue("uModelView", toQt(modelView));
    solidProgram_->setUniformValue("uNormalMatrix", QMatrix3x3(Eigen::Matrix<float, 3, 3, Eigen::RowMajor>(normal).data()));
    solidProgram_->setUniformValue("uColor", QVector4D(solid.color[0], solid.color[1], solid.color[2], solid.color[3]));
    glDrawElements(GL_TRIANGLES, sphereIndexCount_, GL_UNSIGNED_INT, nullptr);
  }
  sphereVao_.release();
  solidProgram_->release();
  glFrontFace(GL_CCW);
  glDisable(GL_CULL_FACE);
}

void HandleRenderer::drawVertices(const Eigen::Matrix4f& viewProjection, const std::vector<OverlayVertex>& vertices, bool points,
                                  float pointSize) {
  if (vertices.empty()) return;
  lineProgram_->bind();
  lineProgram_->setUniformValue("uViewProjection", toQt(viewProjection));
  lineProgram_->setUniformValue("uPointSize", pointSize);
  lineProgram_->setUniformValue("uRound", points);
  lineVao_.bind();
  lineBuffer_.bind();
  lineBuffer_.allocate(vertices.data(), int(vertices.size() * sizeof(OverlayVertex)));
  if (points) glEnable(GL_PROGRAM_POINT_SIZE);
  else
    glLineWidth(2.0f);  // wide lines are optional in the core profile: where unsupported they stay 1 pixel
  glDrawArrays(points ? GL_POINTS : GL_LINES, 0, GLsizei(vertices.size()));
  if (points) glDisable(GL_PROGRAM_POINT_SIZE);
  else
    glLineWidth(1.0f);
  while (glGetError() != GL_NO_ERROR) {}
  lineBuffer_.release();
  lineVao_.release();
  lineProgram_->release();
}

}  // namespace posemls::ui
