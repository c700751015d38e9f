#pragma once
// The 3D view: shows the document's mesh and its handles through an orbit camera. Middle
// drag (or Alt + left drag, for trackpads) orbits, Shift with either pans, the wheel
// zooms towards the point under the cursor. The left button, the keys and the wheel over
// a handle go to the active tool: posing (PoseTool) or, while the rig is edited, building
// it (RigTool).
//
// It draws through a QOpenGLWidget filling it. On platforms whose windows cannot show
// one (Qt 6.4's "offscreen", "minimal", "vnc", "linuxfb": showing it there crashes in
// Qt), it draws with the same renderers into an offscreen framebuffer and paints the
// picture instead, so the window works, and is testable, everywhere.

#include <Eigen/Core>
#include <QImage>
#include <QPoint>
#include <QWidget>
#include <memory>

#include "viewport/camera.h"
#include "viewport/handle_renderer.h"
#include "viewport/mesh_renderer.h"
#include "viewport/onion_skin.h"
#include "viewport/view_ray.h"

namespace posemls {
struct ViewSettings;
}

namespace posemls::ui {

class Document;
class OffscreenRenderer;
class PoseTool;
class RigTool;
class MarkerTool;
class ViewportTool;

class Viewport : public QWidget {
  Q_OBJECT

 public:
  explicit Viewport(Document& document, QWidget* parent = nullptr);
  ~Viewport() override;

  const OrbitCamera& camera() const { return camera_; }
  bool wireframe() const { return options_.wireframe; }
  bool handlesVisible() const { return showHandles_; }
  bool influenceVisible() const { return options_.influence; }
  /// The onion skin (viewport_onion_skin.cpp): on, ghosts each side, frames between them.
  bool onionSkin() const { return onion_.on; }
  int onionFrames() const { return onion_.frames; }
  int onionStep() const { return onion_.step; }
  const OnionSkinCache& onionSkinCache() const { return onionCache_; }
  /// True when drawing through a QOpenGLWidget, false for the offscreen fallback.
  bool usesOpenGlWidget() const { return canvas_ != nullptr; }
  /// "OpenGL <version>, <renderer>" once the view has drawn; empty before.
  QString glDescription() const;
  /// Draws a frame now and returns it (device pixels); a null image if OpenGL failed.
  QImage grabFramebuffer();

  PoseTool& poseTool() { return *poseTool_; }
  RigTool& rigTool() { return *rigTool_; }
  /// Placing fit markers: while it runs it has every click and key (tools/marker_tool.h).
  MarkerTool& markerTool() { return *markerTool_; }

  /// The view's size in widget pixels, and the ray under a widget pixel.
  Eigen::Vector2f viewSize() const { return {float(std::max(width(), 1)), float(std::max(height(), 1))}; }
  Ray rayAt(const Eigen::Vector2f& pixel) const { return viewRay(camera_, pixel, viewSize()); }
  /// Where a world point appears (widget pixels), or a point off the view when behind the eye.
  QPointF pixelOf(const Eigen::Vector3f& point) const;

  /// A key pressed while the focus is elsewhere (ViewportKeyRouter): the view's own
  /// shortcuts (Tab, the playback keys) or the active tool take it. True if one did; the
  /// view then takes the focus, so the keys that follow (X, Y, Z, digits, Enter) reach it.
  bool takeKey(QKeyEvent* event);

  /// The camera and display flags as a project stores them, and back.
  ViewSettings viewSettings() const;
  void applyViewSettings(const ViewSettings& view);

  QSize sizeHint() const override { return {960, 720}; }

  /// What the last frame cost: uploading what changed, and drawing (mesh, ground, overlays).
  struct FrameTimings {
    double uploadMs = 0.0;
    double drawMs = 0.0;
  };
  const FrameTimings& lastFrameTimings() const { return timings_; }
  /// Waits for the GPU at the end of every frame, so drawMs is the drawing's real cost
  /// (the pipeline benchmark; interactive use leaves it off).
  void setFinishFrames(bool on) { finishFrames_ = on; }

  /// Whether the platform's windows can show a QOpenGLWidget.
  static bool platformSupportsOpenGlWidget();

 public slots:
  /// Aims the camera at the whole mesh (keeps the viewing direction).
  void frameAll();
  /// Aims the camera at the selected handles (all of the mesh without a selection).
  void frameSelected();
  /// Turns to a named view and frames the mesh.
  void showView(ViewPreset preset);
  void setWireframe(bool on);
  void setHandlesVisible(bool on);
  /// Colours the mesh by the active handle's weight (a heat map).
  void setInfluenceVisible(bool on);
  /// Shows the posed mesh at onionFrames() frames onionStep() apart before (blue) and
  /// after (green) the current frame, tinted and translucent. Off by default.
  void setOnionSkin(bool on);
  void setOnionFrames(int frames);  ///< clamped to 1..ViewSettings::kMaxOnionFrames
  void setOnionStep(int step);      ///< clamped to 1..ViewSettings::kMaxOnionStep
  /// Draws again (the scene or the tools changed).
  void refresh();
  /// For the tools: a message for the status bar (empty clears it) and an error report.
  void showStatus(const QString& text) { emit statusMessage(text); }
  void reportError(const QString& message) { emit errorOccurred(message); }

 signals:
  /// The camera moved (orbit, pan, zoom, frame).
  void cameraChanged();
  void wireframeChanged(bool on);
  void handlesVisibleChanged(bool on);
  void influenceVisibleChanged(bool on);
  void onionSkinChanged(bool on);
  void onionFramesChanged(int frames);
  void onionStepChanged(int step);
  /// OpenGL could not draw (no context, old driver, shader error); `message` says why.
  /// Sent once, queued, so a receiver may open a dialog.
  void renderingFailed(const QString& message);
  /// What a tool is doing, for the status bar; empty when done.
  void statusMessage(const QString& text);
  /// An edit from the view failed; core's message.
  void errorOccurred(const QString& message);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  /// While markers are placed, Space, Enter, Backspace and Esc are the marker tool's, not
  /// the window's shortcuts (Space plays).
  bool event(QEvent* event) override;

 private:
  class Canvas;  // the QOpenGLWidget, defined in viewport.cpp
  enum class Drag { None, Orbit, Pan };

  /// Uploads what changed and draws a frame with the renderers, whose context is current.
  void drawFrame(MeshRenderer& renderer, HandleRenderer& handles, QSize pixelSize);
  void uploadScene(MeshRenderer& renderer);
  QImage drawOffscreen();
  void markMeshChanged();
  void markPositionsChanged();
  void markInfluenceChanged();
  /// The ghosts must be posed again (`edited`: an edit, not a move to another frame).
  void markGhostsChanged(bool edited);
  void connectOnionSkin();
  /// Poses (or takes from the cache) and uploads the ghosts for this frame.
  void updateGhosts(MeshRenderer& renderer);
  void reportFailure(const QString& message);
  ViewportTool& tool();
  QSize pixelSize() const;
  float aspect() const;

  Document& document_;
  OrbitCamera camera_;
  RenderOptions options_;
  bool showHandles_ = true;
  Canvas* canvas_ = nullptr;                      // the QOpenGLWidget path
  std::unique_ptr<OffscreenRenderer> offscreen_;  // or the fallback path
  std::unique_ptr<PoseTool> poseTool_;
  std::unique_ptr<RigTool> rigTool_;
  std::unique_ptr<MarkerTool> markerTool_;

  static constexpr int kNothingUploaded = -2;
  // What each of the renderer's meshes holds ([0] MeshSlot::Full, [1] MeshSlot::Proxy).
  struct UploadedMesh {
    int generation = kNothingUploaded;  // the proxy generation uploaded; -1 the full mesh
    bool positionsStale = false;        // stream positions and normals before it is drawn
    bool influenceStale = true;         // upload the influence values before it is drawn
  };
  UploadedMesh uploaded_[2];
  bool meshDirty_ = true;      // a new mesh or renderer: both slots start over
  bool groundPlaced_ = false;  // the ground sits under the current mesh
  FrameTimings timings_;
  bool finishFrames_ = false;
  void markInfluenceStale();
  struct Onion {
    bool on = false;
    int frames = 2, step = 1;
  } onion_;
  OnionSkinCache onionCache_;
  bool ghostsDirty_ = true;         // pose and upload the ghosts at the next frame
  bool ghostTopologyDirty_ = true;  // a new ghost source (mesh or proxy): the cache starts over
  bool ghostUploadDirty_ = true;    // the renderer needs the ghosts' triangles again
  double ghostsFrame_ = 0.0;        // the current frame the ghosts were made round
  bool failed_ = false;             // rendering failed: stop trying, say so once
  QString failure_;
  bool autoFramed_ = true;  // the user has not moved the camera since the last frame: reframe on resize
  Drag drag_ = Drag::None;
  QPoint lastPos_;
};

}  // namespace posemls::ui
