#include "mesh_renderer.h"

#include <QOpenGLContext>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "camera.h"
#include "eigen_qt.h"
#include "posemls/errors.h"

namespace posemls::ui {

namespace {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "vertex arrays are uploaded as packed float triples");
static_assert(sizeof(Triangle) == 3 * sizeof(std::uint32_t), "triangles are uploaded as packed index triples");

// Shared GLSL: colour handling. Lighting is done in linear light; each program writes
// display-referred sRGB itself, so the framebuffer needs no sRGB capability.
constexpr const char* kColorGlsl = R"(
vec3 srgbToLinear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 linearToSrgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }
// Narkowicz's fit of the ACES filmic curve: soft highlights, keeps mid-tones.
vec3 toneMap(vec3 x) { return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }
)";

// A full-screen triangle from gl_VertexID with a vertical gradient and a faint vignette.
constexpr const char* kBackgroundVertex = R"(#version 330 core
out vec2 vUv;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  vUv = p;
  gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0);
}
)";

constexpr const char* kBackgroundFragment = R"(
in vec2 vUv;
out vec4 fragColor;
uniform vec3 uTop;     // sRGB
uniform vec3 uBottom;  // sRGB
void main() {
  vec3 top = srgbToLinear(uTop), bottom = srgbToLinear(uBottom);
  vec3 c = mix(bottom, top, smoothstep(0.0, 1.0, vUv.y));
  vec2 d = vUv - vec2(0.5, 0.55);
  c *= 1.0 - 0.35 * dot(d, d);
  fragColor = vec4(linearToSrgb(c), 1.0);
}
)";

constexpr const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uView;        // rigid, so its 3x3 part also maps normals
uniform mat4 uProjection;
out vec3 vViewPosition;
out vec3 vViewNormal;
void main() {
  vec4 p = uView * vec4(aPosition, 1.0);
  vViewPosition = p.xyz;
  vViewNormal = mat3(uView) * aNormal;
  gl_Position = uProjection * p;
}
)";

// Passes triangles through and gives each corner its distance in pixels to the opposite
// edge; interpolated without perspective, the minimum is the distance to the nearest edge.
constexpr const char* kMeshGeometry = R"(#version 330 core
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 vViewPosition[];
in vec3 vViewNormal[];
out vec3 gViewPosition;
out vec3 gViewNormal;
noperspective out vec3 gEdgeDistance;
flat out float gSmallestHeight;  // the triangle's, in pixels: small triangles get fainter lines
uniform vec2 uViewportSize;
void main() {
  vec2 p[3];
  bool inFront = true;
  for (int i = 0; i < 3; ++i) {
    vec4 c = gl_in[i].gl_Position;
    inFront = inFront && c.w > 1e-6;
    p[i] = 0.5 * uViewportSize * c.xy / max(c.w, 1e-6);
  }
  vec2 e1 = p[1] - p[0], e2 = p[2] - p[0];
  float twiceArea = abs(e1.x * e2.y - e1.y * e2.x);
  vec3 lengths = vec3(length(p[2] - p[1]), length(e2), length(e1));
  vec3 heights = inFront ? twiceArea / max(lengths, vec3(1e-6)) : vec3(1e6);
  for (int i = 0; i < 3; ++i) {
    gViewPosition = vViewPosition[i];
    gViewNormal = vViewNormal[i];
    gSmallestHeight = min(heights.x, min(heights.y, heights.z));
    gEdgeDistance = inFront ? vec3(i == 0 ? heights.x : 0.0, i == 1 ? heights.y : 0.0, i == 2 ? heights.z : 0.0)
                            : vec3(1e6);
    gl_Position = gl_in[i].gl_Position;
    EmitVertex();
  }
  EndPrimitive();
}
)";

// Studio lighting in view space, so the model is always lit from the camera's side:
// a warm key from the upper left, a cool fill from the right, a rim from behind, and a
// hemisphere ambient keyed to world up. Clay: diffuse with a soft, weak highlight.
constexpr const char* kMeshFragment = R"(
in vec3 gViewPosition;
in vec3 gViewNormal;
noperspective in vec3 gEdgeDistance;
flat in float gSmallestHeight;
out vec4 fragColor;
uniform vec3 uAlbedo;      // sRGB
uniform vec3 uUpView;      // world +Y in view space
uniform bool uWireframe;
uniform vec3 uWireColor;   // sRGB

vec3 light(vec3 n, vec3 v, vec3 albedo, vec3 dir, vec3 color, float specular) {
  vec3 l = normalize(dir);
  float ndl = max(dot(n, l), 0.0);
  vec3 h = normalize(l + v);
  float spec = specular * pow(max(dot(n, h), 0.0), 24.0) * ndl;
  return color * (albedo * ndl + vec3(spec));
}

void main() {
  vec3 n = normalize(gViewNormal);
  if (!gl_FrontFacing) n = -n;  // open meshes show their inside lit, not black
  vec3 v = normalize(-gViewPosition);
  vec3 albedo = srgbToLinear(uAlbedo);

  float up = dot(n, normalize(uUpView));
  vec3 sky = vec3(0.17, 0.19, 0.23), ground = vec3(0.06, 0.055, 0.05);
  vec3 c = albedo * mix(ground, sky, 0.5 + 0.5 * up);
  c += light(n, v, albedo, vec3(-0.65, 0.60, 0.45), vec3(1.00, 0.94, 0.86) * 1.45, 0.14);
  c += light(n, v, albedo, vec3(0.85, 0.05, 0.35), vec3(0.55, 0.64, 0.80) * 0.22, 0.03);
  c += light(n, v, albedo, vec3(0.30, 0.50, -0.90), vec3(1.00, 0.98, 0.95) * 1.1, 0.0);
  float fresnel = pow(1.0 - max(dot(n, v), 0.0), 4.0);
  c += 0.05 * fresnel * sky;

  vec3 shaded = linearToSrgb(toneMap(c));
  if (uWireframe) {
    float d = min(gEdgeDistance.x, min(gEdgeDistance.y, gEdgeDistance.z));
    float line = exp2(-1.6 * d * d);  // about a pixel wide, anti-aliased
    // Where triangles are a few pixels across their edges would paint the surface solid.
    float density = mix(0.55, 1.0, smoothstep(2.0, 8.0, gSmallestHeight));
    shaded = mix(shaded, uWireColor, 0.8 * line * density);
  }
  fragColor = vec4(shaded, 1.0);
}
)";

// A square on the ground plane; the fragment shader draws an anti-aliased grid on it
// that fades with distance and where its lines crowd, axis lines, and a contact shadow.
constexpr const char* kGroundVertex = R"(#version 330 core
uniform mat4 uViewProjection;
uniform vec3 uCenter;
uniform float uHalfSize;
out vec3 vWorld;
void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1)) * 2.0 - 1.0;
  vWorld = uCenter + vec3(corner.x, 0.0, corner.y) * uHalfSize;
  gl_Position = uViewProjection * vec4(vWorld, 1.0);
}
)";

constexpr const char* kGroundFragment = R"(
in vec3 vWorld;
out vec4 fragColor;
uniform vec3 uCenter;
uniform float uHalfSize;
uniform float uSpacing;
uniform vec2 uShadowCenter;
uniform vec2 uShadowRadii;

// Coverage of lines at integer values of `coord`, about `width` pixels wide.
float gridLines(vec2 coord, float width) {
  vec2 d = fwidth(coord);
  vec2 g = abs(fract(coord - 0.5) - 0.5) / max(d, vec2(1e-6));
  float cover = 1.0 - clamp(min(g.x, g.y) - 0.5 * width + 0.5, 0.0, 1.0);
  return cover * (1.0 - smoothstep(0.12, 0.4, max(d.x, d.y)));  // fade where lines crowd
}

float axisLine(float coord, float width) {
  float d = fwidth(coord);
  return 1.0 - clamp(abs(coord) / max(d, 1e-6) - 0.5 * width + 0.5, 0.0, 1.0);
}

void main() {
  vec2 p = vWorld.xz;
  float fade = 1.0 - smoothstep(0.05, 0.6, length(p - uCenter.xz) / uHalfSize);
  float minor = gridLines(p / uSpacing, 1.0) * 0.07;
  float major = gridLines(p / (10.0 * uSpacing), 1.4) * 0.20;
  vec4 lines = vec4(vec3(0.62, 0.64, 0.67), max(minor, major));
  float ax = axisLine(p.y / uSpacing, 1.6) * 0.45;  // the X axis (z = 0), red
  float az = axisLine(p.x / uSpacing, 1.6) * 0.45;  // the Z axis (x = 0), blue
  lines = mix(lines, vec4(0.78, 0.33, 0.33, 1.0), ax);
  lines = mix(lines, vec4(0.33, 0.48, 0.85, 1.0), az);
  lines.a = max(lines.a, max(ax, az));
  lines.a *= fade;

  float shadow = 0.0;
  if (uShadowRadii.x > 0.0) {
    float r = length((p - uShadowCenter) / uShadowRadii);
    shadow = 0.6 * (1.0 - smoothstep(0.0, 1.0, r)) * (1.0 - smoothstep(0.0, 1.0, r));
  }
  // Lines over the shadow, both over what is behind (blending: alpha, 1 - alpha).
  float alpha = lines.a + shadow * (1.0 - lines.a);
  vec3 color = alpha > 0.0 ? lines.rgb * lines.a / alpha : vec3(0.0);
  fragColor = vec4(color, alpha);
}
)";

std::unique_ptr<QOpenGLShaderProgram> buildProgram(const char* name, const char* vertex, const char* geometry,
                                                    const char* fragment) {
  auto program = std::make_unique<QOpenGLShaderProgram>();
  const auto fail = [&](const char* stage) {
    const auto* context = QOpenGLContext::currentContext();
    const char* version =
        context ? reinterpret_cast<const char*>(context->functions()->glGetString(GL_VERSION)) : nullptr;
    throw Error(std::string("OpenGL: the ") + name + " " + stage + " shader failed (PoseMLS needs OpenGL 3.3; this is " +
                (version ? version : "no context") + "): " + program->log().trimmed().toStdString());
  };
  const QByteArray fragmentSource = QByteArray("#version 330 core\n") + kColorGlsl + fragment;
  if (!program->addShaderFromSourceCode(QOpenGLShader::Vertex, vertex)) fail("vertex");
  if (geometry && !program->addShaderFromSourceCode(QOpenGLShader::Geometry, geometry)) fail("geometry");
  if (!program->addShaderFromSourceCode(QOpenGLShader::Fragment, fragmentSource)) fail("fragment");
  program->bindAttributeLocation("aPosition", 0);
  program->bindAttributeLocation("aNormal", 1);
  if (!program->link()) fail("program link of the");
  return program;
}

Eigen::Vector3f srgb(float r, float g, float b) { return {r, g, b}; }

}  // namespace

QSurfaceFormat MeshRenderer::surfaceFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(4);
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

  backgroundProgram_ = buildProgram("background", kBackgroundVertex, nullptr, kBackgroundFragment);
  meshProgram_ = buildProgram("mesh", kMeshVertex, kMeshGeometry, kMeshFragment);
  groundProgram_ = buildProgram("ground", kGroundVertex, nullptr, kGroundFragment);

  if (!meshVao_.create() || !emptyVao_.create()) throw Error("OpenGL: cannot create a vertex array object");
  positionBuffer_.create();
  positionBuffer_.setUsagePattern(QOpenGLBuffer::DynamicDraw);
  normalBuffer_.create();
  normalBuffer_.setUsagePattern(QOpenGLBuffer::DynamicDraw);
  indexBuffer_.create();
  indexBuffer_.setUsagePattern(QOpenGLBuffer::StaticDraw);

  meshVao_.bind();
  positionBuffer_.bind();
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  normalBuffer_.bind();
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  indexBuffer_.bind();  // recorded in the VAO; not released while it is bound
  meshVao_.release();
  normalBuffer_.release();

  vertexCount_ = indexCount_ = 0;
  initialized_ = true;
}

void MeshRenderer::release() {
  backgroundProgram_.reset();
  meshProgram_.reset();
  groundProgram_.reset();
  meshVao_.destroy();
  emptyVao_.destroy();
  positionBuffer_.destroy();
  normalBuffer_.destroy();
  indexBuffer_.destroy();
  vertexCount_ = indexCount_ = 0;
  initialized_ = false;
}

void MeshRenderer::setMesh(const std::vector<Eigen::Vector3f>& positions, const std::vector<Eigen::Vector3f>& normals,
                           const std::vector<Triangle>& triangles) {
  if (!initialized_) throw Error("OpenGL: setMesh before the renderer was initialised");
  if (normals.size() != positions.size()) {
    throw Error("renderer: " + std::to_string(normals.size()) + " normals for " + std::to_string(positions.size()) +
                " positions");
  }
  const auto bytes = [](const auto& v) { return int(v.size() * sizeof(v[0])); };
  positionBuffer_.bind();
  positionBuffer_.allocate(positions.data(), bytes(positions));
  normalBuffer_.bind();
  normalBuffer_.allocate(normals.data(), bytes(normals));
  normalBuffer_.release();
  meshVao_.bind();  // the index buffer is VAO state
  indexBuffer_.bind();
  indexBuffer_.allocate(triangles.data(), bytes(triangles));
  meshVao_.release();
  vertexCount_ = positions.size();
  indexCount_ = 3 * triangles.size();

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

void MeshRenderer::setPositions(const std::vector<Eigen::Vector3f>& positions,
                                const std::vector<Eigen::Vector3f>& normals) {
  if (positions.size() != vertexCount_ || normals.size() != vertexCount_) {
    throw Error("renderer: " + std::to_string(positions.size()) + " positions and " + std::to_string(normals.size()) +
                " normals streamed, the mesh has " + std::to_string(vertexCount_) + " vertices");
  }
  if (vertexCount_ == 0) return;
  const int bytes = int(vertexCount_ * sizeof(Eigen::Vector3f));
  positionBuffer_.bind();
  positionBuffer_.write(0, positions.data(), bytes);  // glBufferSubData
  normalBuffer_.bind();
  normalBuffer_.write(0, normals.data(), bytes);
  normalBuffer_.release();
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
  if (indexCount_ > 0) {
    drawMesh(camera, pixelSize, options);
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
  meshProgram_->bind();
  meshProgram_->setUniformValue("uView", toQt(view));
  meshProgram_->setUniformValue("uProjection", toQt(camera.projectionMatrix(aspect)));
  meshProgram_->setUniformValue("uViewportSize", QVector2D(float(pixelSize.width()), float(pixelSize.height())));
  meshProgram_->setUniformValue("uUpView", toQt(Eigen::Vector3f(view.block<3, 3>(0, 0) * Eigen::Vector3f::UnitY())));
  meshProgram_->setUniformValue("uAlbedo", toQt(srgb(0.74f, 0.70f, 0.65f)));
  meshProgram_->setUniformValue("uWireframe", options.wireframe);
  meshProgram_->setUniformValue("uWireColor", toQt(srgb(0.16f, 0.17f, 0.20f)));
  meshVao_.bind();
  glDrawElements(GL_TRIANGLES, GLsizei(indexCount_), GL_UNSIGNED_INT, nullptr);
  meshVao_.release();
  meshProgram_->release();
}

void MeshRenderer::drawGround(const OrbitCamera& camera, QSize pixelSize) {
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  const float aspect = float(pixelSize.width()) / float(std::max(pixelSize.height(), 1));
  groundProgram_->bind();
  groundProgram_->setUniformValue("uViewProjection", toQt(Eigen::Matrix4f(camera.projectionMatrix(aspect) * camera.viewMatrix())));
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
