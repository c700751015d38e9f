#pragma once
// The 3D view: shows the document's mesh through an orbit camera and turns mouse input
// into camera moves. Middle drag (or Alt + left drag, for trackpads) orbits, Shift with
// either pans, the wheel zooms towards the point under the cursor. The left button
// alone is left free for picking handles.
//
// It draws through a QOpenGLWidget filling it. On platforms whose windows cannot show
// one (Qt 6.4's "offscreen", "minimal", "vnc", "linuxfb": showing it there crashes in
// Qt), it draws with the same MeshRenderer into an offscreen framebuffer and paints
// the picture instead, so the window works, and is testable, everywhere.

#include <QImage>
#include <QPoint>
#include <QWidget>
#include <memory>

#include "camera.h"
#include "mesh_renderer.h"

namespace posemls::ui {

class Document;
class OffscreenRenderer;

class Viewport : public QWidget {
  Q_OBJECT

 public:
  explicit Viewport(Document& document, QWidget* parent = nullptr);
  ~Viewport() override;

  const OrbitCamera& camera() const { return camera_; }
  bool wireframe() const { return options_.wireframe; }
  /// True when drawing through a QOpenGLWidget, false for the offscreen fallback.
  bool usesOpenGlWidget() const { return canvas_ != nullptr; }
  /// "OpenGL <version>, <renderer>" once the view has drawn; empty before.
  QString glDescription() const;
  /// Draws a frame now and returns it (device pixels); a null image if OpenGL failed.
  QImage grabFramebuffer();

  QSize sizeHint() const override { return {960, 720}; }

  /// Whether the platform's windows can show a QOpenGLWidget.
  static bool platformSupportsOpenGlWidget();

 public slots:
  /// Aims the camera at the whole mesh (keeps the viewing direction).
  void frameAll();
  /// Turns to a named view and frames the mesh.
  void showView(ViewPreset preset);
  void setWireframe(bool on);

 signals:
  /// The camera moved (orbit, pan, zoom, frame).
  void cameraChanged();
  void wireframeChanged(bool on);
  /// OpenGL could not draw (no context, old driver, shader error); `message` says why.
  /// Sent once, queued, so a receiver may open a dialog.
  void renderingFailed(const QString& message);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  class Canvas;  // the QOpenGLWidget, defined in viewport.cpp
  enum class Drag { None, Orbit, Pan };

  /// Uploads what changed and draws a frame with `renderer`, whose context is current.
  void drawFrame(MeshRenderer& renderer, QSize pixelSize);
  QImage drawOffscreen();
  void redraw();
  void markMeshChanged();
  void markPositionsChanged();
  void reportFailure(const QString& message);
  QSize pixelSize() const;
  float aspect() const;

  Document& document_;
  OrbitCamera camera_;
  RenderOptions options_;
  Canvas* canvas_ = nullptr;                       // the QOpenGLWidget path
  std::unique_ptr<OffscreenRenderer> offscreen_;   // or the fallback path

  bool meshDirty_ = true;        // upload the whole mesh at the next frame
  bool positionsDirty_ = false;  // stream positions and normals at the next frame
  bool failed_ = false;          // rendering failed: stop trying, say so once
  QString failure_;
  bool autoFramed_ = true;       // the user has not moved the camera since the last frame: reframe on resize
  Drag drag_ = Drag::None;
  QPoint lastPos_;
};

}  // namespace posemls::ui
