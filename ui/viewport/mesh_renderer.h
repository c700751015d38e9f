#pragma once
// Draws the scene with OpenGL 3.3 core: a gradient background, the mesh smooth-shaded
// in a neutral clay with a studio light rig (hemisphere, key, fill, rim; tone-mapped,
// gamma-correct), an optional anti-aliased wireframe overlay (screen-space edge
// distances from a geometry shader), and a fading ground grid with a contact shadow.
// One class for the interactive viewport and the headless screenshot, so they agree.
//
// Positions and normals live in separate vertex buffers: setPositions() streams a
// deformed frame with glBufferSubData and leaves the topology (index buffer) alone.
// The full mesh and its display proxy each keep their own buffers (MeshSlot), so that
// switching between them at the start and end of a drag uploads no topology: at 2.8M
// vertices re-uploading the full mesh's 133 MB took 180-330 ms on llvmpipe.
// Every call needs the owner's OpenGL context current.

#include <Eigen/Core>
#include <QOpenGLBuffer>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <QSize>
#include <QString>
#include <QSurfaceFormat>
#include <memory>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "viewport/ghost_renderer.h"

namespace posemls::ui {

class OrbitCamera;

struct RenderOptions {
  bool wireframe = false;  ///< draw triangle edges over the shading
  bool ground = true;      ///< draw the ground grid and contact shadow under the mesh
  bool influence = false;  ///< colour the mesh by setInfluence()'s values (a heat map)
};

/// Which of the renderer's two meshes an upload fills and render() draws.
enum class MeshSlot { Full, Proxy };

class MeshRenderer : protected QOpenGLExtraFunctions {
 public:
  MeshRenderer();
  ~MeshRenderer();
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  /// The surface format the renderer needs: OpenGL 3.3 core, 24-bit depth, 4x MSAA.
  /// main() makes it the default before the QApplication exists.
  static QSurfaceFormat surfaceFormat();
  /// The multisampling of every view and offscreen picture made after the call (4 by
  /// default; the application chooses at start, see gl_capabilities.h).
  static void setSamples(int samples);

  /// Compiles the shaders and creates the buffers in the current context. Throws
  /// posemls::Error naming the shader and quoting the driver's log if the context
  /// cannot run them (it needs OpenGL 3.3).
  void initialize();
  bool isInitialized() const { return initialized_; }
  /// Frees every GL object; the context they were made in must be current. Safe to
  /// call twice. initialize() may be called again afterwards (e.g. a new context).
  void release();

  /// Chooses the mesh that setMesh(), setPositions() and setInfluence() fill and render()
  /// draws (Full until told otherwise). The other keeps its buffers.
  void selectSlot(MeshSlot slot) { slot_ = slot; }
  MeshSlot slot() const { return slot_; }

  /// Uploads a new mesh into the selected slot: #V positions and normals, #F triangles. Places the ground and
  /// its contact shadow under these positions. An empty mesh draws only the background.
  /// `placeGround` false keeps the ground where it is (the display proxy of the same mesh).
  void setMesh(const std::vector<Eigen::Vector3f>& positions, const std::vector<Eigen::Vector3f>& normals,
               const std::vector<Triangle>& triangles, bool placeGround = true);
  /// Streams new positions and normals for the same topology (glBufferSubData, no
  /// reallocation). Throws posemls::Error if either count differs from setMesh()'s.
  void setPositions(const std::vector<Eigen::Vector3f>& positions, const std::vector<Eigen::Vector3f>& normals);

  /// Uploads one value in [0, 1] per vertex for the influence view (empty: none). Throws
  /// posemls::Error if the count differs from the mesh's. setMesh() clears it.
  void setInfluence(const std::vector<float>& values);

  /// Draws into the bound framebuffer, `pixelSize` large, seen through `camera`.
  void render(const OrbitCamera& camera, QSize pixelSize, const RenderOptions& options);

  /// Waits until the GPU has finished every command given so far (for measurements).
  void finish() { glFinish(); }

  /// The context's GL_VERSION and GL_RENDERER strings, e.g. for the About box.
  QString glVersion() const { return glVersion_; }
  QString glRenderer() const { return glRenderer_; }
  std::size_t vertexCount() const { return current().vertexCount; }
  /// The onion-skin ghosts, drawn after the mesh (none until given some).
  GhostRenderer& ghosts() { return ghosts_; }

 private:
  void drawBackground();
  void drawMesh(const OrbitCamera& camera, QSize pixelSize, const RenderOptions& options);
  void drawGround(const OrbitCamera& camera, QSize pixelSize);

  bool initialized_ = false;
  QString glVersion_;
  QString glRenderer_;

  static int samples_;
  std::unique_ptr<QOpenGLShaderProgram> backgroundProgram_;
  std::unique_ptr<QOpenGLShaderProgram> meshProgram_;  ///< solid: no geometry stage
  std::unique_ptr<QOpenGLShaderProgram> wireProgram_;  ///< a geometry stage for the edge distances
  std::unique_ptr<QOpenGLShaderProgram> groundProgram_;
  QOpenGLVertexArrayObject emptyVao_;  // core profile draws need a bound VAO

  struct MeshBuffers {
    QOpenGLVertexArrayObject vao;
    QOpenGLBuffer positions{QOpenGLBuffer::VertexBuffer};
    QOpenGLBuffer normals{QOpenGLBuffer::VertexBuffer};
    QOpenGLBuffer indices{QOpenGLBuffer::IndexBuffer};
    QOpenGLBuffer influence{QOpenGLBuffer::VertexBuffer};
    std::size_t vertexCount = 0;
    std::size_t indexCount = 0;
    std::size_t influenceCount = 0;
  };
  void createBuffers(MeshBuffers& mesh);
  void destroyBuffers(MeshBuffers& mesh);
  MeshBuffers& current() { return slots_[slot_ == MeshSlot::Proxy]; }
  const MeshBuffers& current() const { return slots_[slot_ == MeshSlot::Proxy]; }
  MeshBuffers slots_[2];
  MeshSlot slot_ = MeshSlot::Full;

  GhostRenderer ghosts_;

  // Where the ground goes, from setMesh()'s positions.
  Eigen::Vector3f groundCenter_ = Eigen::Vector3f::Zero();  ///< on the ground, under the mesh's centre
  float groundHalfSize_ = 1.0f;
  float gridSpacing_ = 0.1f;                                ///< minor lines; major every 10
  Eigen::Vector2f shadowCenter_ = Eigen::Vector2f::Zero();  ///< xz of the contact shadow
  Eigen::Vector2f shadowRadii_ = Eigen::Vector2f::Zero();   ///< its half extents in x and z
};

}  // namespace posemls::ui
