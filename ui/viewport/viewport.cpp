#include "viewport/viewport.h"

#include <QAction>
#include <QElapsedTimer>
#include <QGuiApplication>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLWidget>
#include <QPainter>
#include <QUndoStack>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>

#include "document/display_proxy.h"
#include "document/display_state.h"
#include "document/document.h"
#include "document/weights_service.h"
#include "posemls/base/errors.h"
#include "tools/pose_tool.h"
#include "tools/marker_tool.h"
#include "tools/rig_tool.h"
#include "viewport/handle_geometry.h"
#include "viewport/offscreen_renderer.h"
#include "viewport/overlay_scene.h"
#include "viewport/viewport_canvas.h"

namespace posemls::ui {

namespace {

constexpr float kOrbitRadiansPerPixel = 0.008f;
constexpr float kZoomPerWheelNotch = 0.85f;  // distance factor per 15-degree wheel step

}  // namespace

bool Viewport::platformSupportsOpenGlWidget() {
  const QString platform = QGuiApplication::platformName();
  return platform != "offscreen" && platform != "minimal" && platform != "vnc" && platform != "linuxfb";
}

Viewport::Viewport(Document& document, QWidget* parent)
    : QWidget(parent),
      document_(document),
      poseTool_(std::make_unique<PoseTool>(*this, document)),
      rigTool_(std::make_unique<RigTool>(*this, document)),
      markerTool_(std::make_unique<MarkerTool>(*this, document)) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);  // hover highlights
  setMinimumSize(160, 120);
  if (platformSupportsOpenGlWidget()) {
    canvas_ = new Canvas(*this);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(canvas_);
  } else {
    offscreen_ = std::make_unique<OffscreenRenderer>();
    setAttribute(Qt::WA_OpaquePaintEvent);
  }
  camera_.setView(ViewPreset::ThreeQuarter);
  connect(&document_, &Document::meshChanged, this, &Viewport::markMeshChanged);
  connect(&document_.display(), &DisplayState::positionsChanged, this, &Viewport::markPositionsChanged);
  for (const auto signal : {&Document::rigChanged, &Document::selectionChanged, &Document::clipChanged}) {
    connect(&document_, signal, this, &Viewport::markInfluenceChanged);
  }
  connect(&document_, &Document::editingRigChanged, this, &Viewport::markInfluenceChanged);
  connect(&document_.weights(), &WeightsService::finished, this, &Viewport::markInfluenceChanged);
  connect(&document_, &Document::editingRigChanged, this, [this] {
    poseTool_->cancel();
    rigTool_->cancel();
  });
  connect(&document_, &Document::meshChanged, this, [this] { markerTool_->cancel(); });
  connectOnionSkin();
  // An undo or redo in the middle of a drag (Ctrl+Z while dragging) ends the drag where the
  // undo left the document. The tools' own commits happen after their drags ended.
  connect(document_.undoStack(), &QUndoStack::indexChanged, this, [this] {
    poseTool_->cancel(false);
    rigTool_->cancel(false);
  });
}

Viewport::~Viewport() = default;

QString Viewport::glDescription() const { return canvas_ ? canvas_->glDescription() : offscreen_->glDescription(); }

QSize Viewport::pixelSize() const {
  const qreal ratio = devicePixelRatioF();
  return {std::max(1, int(std::lround(width() * ratio))), std::max(1, int(std::lround(height() * ratio)))};
}

float Viewport::aspect() const { return height() > 0 ? float(width()) / float(height()) : 4.0f / 3.0f; }

void Viewport::refresh() {
  if (canvas_) canvas_->update();
  else
    update();
}

ViewportTool& Viewport::tool() {
  if (markerTool_->active()) return *markerTool_;
  if (document_.editingRig()) return *rigTool_;
  return *poseTool_;
}

QPointF Viewport::pixelOf(const Eigen::Vector3f& point) const {
  const auto at = projectToPixel(camera_, point, viewSize());
  return at ? QPointF(at->x(), at->y()) : QPointF(-1e6, -1e6);
}

ViewSettings Viewport::viewSettings() const {
  ViewSettings view;
  const float degrees = 180.0f / std::numbers::pi_v<float>;
  view.yawDegrees = camera_.yaw() * degrees;
  view.pitchDegrees = camera_.pitch() * degrees;
  view.distance = camera_.distance();
  view.target = camera_.target();
  view.showHandles = showHandles_;
  view.wireframe = options_.wireframe;
  view.influence = options_.influence;
  view.onionSkin = onion_.on;
  view.onionFrames = onion_.frames;
  view.onionStep = onion_.step;
  return view;
}

void Viewport::applyViewSettings(const ViewSettings& view) {
  setWireframe(view.wireframe);
  setHandlesVisible(view.showHandles);
  setInfluenceVisible(view.influence);
  setOnionFrames(view.onionFrames);
  setOnionStep(view.onionStep);
  setOnionSkin(view.onionSkin);
  if (view.distance <= 0.0f) return;  // frame all, as the mesh change did
  const float radians = std::numbers::pi_v<float> / 180.0f;
  camera_.setAngles(view.yawDegrees * radians, view.pitchDegrees * radians);
  camera_.setTarget(view.target);
  camera_.setDistance(view.distance);
  autoFramed_ = false;
  emit cameraChanged();
  refresh();
}

void Viewport::frameAll() {
  camera_.frame(boundingBox(document_.display().positions()), aspect());
  autoFramed_ = true;
  emit cameraChanged();
  refresh();
}

void Viewport::frameSelected() {
  BoundingBox box;
  const Rig& rig = document_.rig();
  for (int h : document_.selection()) {
    const Eigen::Affine3f shape = handleShapeMatrix(rig.handles[std::size_t(h)], document_.globals()[std::size_t(h)]);
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3f unit(corner & 1 ? 1.0f : -1.0f, corner & 2 ? 1.0f : -1.0f, corner & 4 ? 1.0f : -1.0f);
      const Eigen::Vector3f p = shape * unit;
      box.min = box.min.cwiseMin(p);
      box.max = box.max.cwiseMax(p);
    }
  }
  if (!(box.min.x() <= box.max.x())) {
    frameAll();
    return;
  }
  camera_.frame(box, aspect());
  autoFramed_ = false;
  emit cameraChanged();
  refresh();
}

void Viewport::setHandlesVisible(bool on) {
  if (on == showHandles_) return;
  showHandles_ = on;
  emit handlesVisibleChanged(on);
  refresh();
}

void Viewport::setInfluenceVisible(bool on) {
  if (on == options_.influence) return;
  options_.influence = on;
  markInfluenceStale();
  emit influenceVisibleChanged(on);
  refresh();
}

void Viewport::markInfluenceChanged() {
  markInfluenceStale();
  refresh();
}

void Viewport::markInfluenceStale() {
  for (UploadedMesh& slot : uploaded_) slot.influenceStale = true;
}

void Viewport::showView(ViewPreset preset) {
  camera_.setView(preset, document_.characterForward());
  frameAll();
}

void Viewport::setWireframe(bool on) {
  if (on == options_.wireframe) return;
  options_.wireframe = on;
  emit wireframeChanged(on);
  refresh();
}

void Viewport::markMeshChanged() {
  meshDirty_ = true;
  groundPlaced_ = false;  // a new mesh: place the ground anew
  frameAll();
}

void Viewport::markPositionsChanged() {
  for (UploadedMesh& slot : uploaded_) slot.positionsStale = true;
  refresh();
}

void Viewport::drawFrame(MeshRenderer& renderer, HandleRenderer& handles, QSize pixelSize) {
  try {
    QElapsedTimer timer;
    timer.start();
    uploadScene(renderer);
    updateGhosts(renderer);
    timings_.uploadMs = double(timer.nsecsElapsed()) * 1e-6;
    timer.restart();
    renderer.render(camera_, pixelSize, options_);
    OverlayScene overlay;
    HandleHighlight highlight;
    highlight.selection = document_.selection();
    tool().decorate(overlay, highlight);
    OverlayScene scene;
    if (showHandles_) addHandles(scene, document_.rig(), document_.globals(), highlight);
    scene.lines.insert(scene.lines.end(), overlay.lines.begin(), overlay.lines.end());
    scene.points.insert(scene.points.end(), overlay.points.begin(), overlay.points.end());
    handles.render(camera_, pixelSize, scene);
    if (finishFrames_) renderer.finish();
    timings_.drawMs = double(timer.nsecsElapsed()) * 1e-6;
  } catch (const std::exception& e) {
    reportFailure(QString::fromStdString(e.what()));
  }
}

void Viewport::uploadScene(MeshRenderer& renderer) {
  // The full mesh, or the display proxy while the document shows it (its own topology,
  // in its own slot: the full mesh stays on the GPU while a drag draws the proxy).
  const bool proxy = document_.display().showingProxy();
  const int generation = proxy ? document_.display().displayProxy().generation() : -1;
  if (meshDirty_) {
    for (UploadedMesh& slot : uploaded_) slot = UploadedMesh{};
    meshDirty_ = false;
  }
  renderer.selectSlot(proxy ? MeshSlot::Proxy : MeshSlot::Full);
  UploadedMesh& uploaded = uploaded_[proxy ? 1 : 0];
  const auto& positions = proxy ? document_.display().displayProxy().positions() : document_.display().positions();
  const auto& normals = proxy ? document_.display().displayProxy().normals() : document_.display().normals();
  if (uploaded.generation != generation) {
    const auto& triangles = proxy ? document_.display().displayProxy().mesh().mesh.triangles : document_.restMesh().triangles;
    renderer.setMesh(positions, normals, triangles, !groundPlaced_);
    groundPlaced_ = true;
    uploaded = UploadedMesh{generation, false, true};
    ghostUploadDirty_ = true;  // a new mesh upload (or renderer) has no ghosts yet
  } else if (uploaded.positionsStale) {
    renderer.setPositions(positions, normals);
    uploaded.positionsStale = false;
  }
  if (uploaded.influenceStale) {
    std::vector<float> influence;
    if (options_.influence) influence = document_.weights().influence(document_.activeHandle());
    if (proxy && !influence.empty()) {
      std::vector<float> subset;
      subset.reserve(document_.display().displayProxy().mesh().sourceVertex.size());
      for (std::uint32_t v : document_.display().displayProxy().mesh().sourceVertex) subset.push_back(influence[v]);
      influence = std::move(subset);
    }
    renderer.setInfluence(influence);
    uploaded.influenceStale = false;
  }
}

QImage Viewport::drawOffscreen() {
  if (failed_) return {};
  try {
    QImage image = offscreen_->render(
        pixelSize(), [this](MeshRenderer& renderer, HandleRenderer& handles) { drawFrame(renderer, handles, pixelSize()); });
    if (failed_) return {};
    image.setDevicePixelRatio(devicePixelRatioF());
    return image;
  } catch (const std::exception& e) {
    reportFailure(QString::fromStdString(e.what()));
    return {};
  }
}

QImage Viewport::grabFramebuffer() {
  if (canvas_) return canvas_->grabFramebuffer();
  return drawOffscreen();
}

void Viewport::paintEvent(QPaintEvent*) {
  if (canvas_) return;  // the canvas covers the viewport
  QPainter painter(this);
  const QImage image = drawOffscreen();
  if (!image.isNull()) {
    painter.drawImage(QPoint(0, 0), image);
    return;
  }
  painter.fillRect(rect(), QColor(38, 40, 45));
  painter.setPen(QColor(200, 200, 200));
  painter.drawText(rect().adjusted(16, 16, -16, -16), Qt::AlignCenter | Qt::TextWordWrap,
                   tr("The 3D view cannot be drawn.\n%1").arg(failure_));
}

void Viewport::reportFailure(const QString& message) {
  if (failed_) return;
  failed_ = true;
  failure_ = message;
  // Queued: this runs inside a paint, where a modal dialog must not open.
  QMetaObject::invokeMethod(
      this, [this, message] { emit renderingFailed(message); }, Qt::QueuedConnection);
}

void Viewport::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (autoFramed_) {
    camera_.frame(boundingBox(document_.display().positions()), aspect());
    emit cameraChanged();
  }
}

void Viewport::mousePressEvent(QMouseEvent* event) {
  const bool alt = event->modifiers() & Qt::AltModifier;
  const bool shift = event->modifiers() & Qt::ShiftModifier;
  if (event->button() == Qt::MiddleButton || (event->button() == Qt::LeftButton && alt)) {
    drag_ = shift ? Drag::Pan : Drag::Orbit;
    lastPos_ = event->position().toPoint();
    setCursor(drag_ == Drag::Pan ? Qt::SizeAllCursor : Qt::ClosedHandCursor);
    event->accept();
    return;
  }
  setFocus(Qt::MouseFocusReason);
  if (tool().mousePress(event)) {
    event->accept();
    return;
  }
  QWidget::mousePressEvent(event);
}

void Viewport::mouseMoveEvent(QMouseEvent* event) {
  if (drag_ == Drag::None) {
    if (tool().mouseMove(event)) event->accept();
    else
      QWidget::mouseMoveEvent(event);
    return;
  }
  const QPoint pos = event->position().toPoint();
  const QPoint delta = pos - lastPos_;
  lastPos_ = pos;
  event->accept();
  if (delta.isNull()) return;
  if (drag_ == Drag::Orbit) {
    // The scene turns with the cursor: dragging right turns the camera left round it.
    camera_.orbit(-kOrbitRadiansPerPixel * float(delta.x()), kOrbitRadiansPerPixel * float(delta.y()));
  } else {
    camera_.pan(float(delta.x()), float(delta.y()), float(std::max(height(), 1)));
  }
  autoFramed_ = false;
  emit cameraChanged();
  refresh();
}

void Viewport::mouseReleaseEvent(QMouseEvent* event) {
  if (drag_ != Drag::None && !(event->buttons() & (Qt::MiddleButton | Qt::LeftButton))) {
    drag_ = Drag::None;
    unsetCursor();
    event->accept();
    return;
  }
  if (tool().mouseRelease(event)) {
    event->accept();
    return;
  }
  QWidget::mouseReleaseEvent(event);
}

bool Viewport::event(QEvent* event) {
  if (event->type() == QEvent::ShortcutOverride && markerTool_->active()) {
    const int key = static_cast<QKeyEvent*>(event)->key();
    if (key == Qt::Key_Space || key == Qt::Key_Return || key == Qt::Key_Enter || key == Qt::Key_Backspace ||
        key == Qt::Key_Escape) {
      event->accept();  // delivered as a key press to keyPressEvent
      return true;
    }
  }
  return QWidget::event(event);
}

void Viewport::keyPressEvent(QKeyEvent* event) {
  if (tool().keyPress(event)) {
    event->accept();
    return;
  }
  QWidget::keyPressEvent(event);
}

bool Viewport::takeKey(QKeyEvent* event) {
  const QKeySequence pressed(event->keyCombination());
  bool taken = false;
  const QList<QAction*> own = actions();
  for (QAction* action : own) {
    if (!taken && action->isEnabled() && action->shortcuts().contains(pressed)) {
      action->trigger();
      taken = true;
    }
  }
  if (!taken) taken = tool().keyPress(event);
  if (!taken) return false;
  event->accept();
  setFocus(Qt::ShortcutFocusReason);
  return true;
}

void Viewport::wheelEvent(QWheelEvent* event) {
  if (tool().wheel(event)) {
    event->accept();
    return;
  }
  const float notches = float(event->angleDelta().y()) / 120.0f;
  if (notches == 0.0f) {
    event->ignore();
    return;
  }
  const QPointF pos = event->position();
  const Eigen::Vector2f ndc(float(2.0 * pos.x() / std::max(width(), 1) - 1.0),
                            float(1.0 - 2.0 * pos.y() / std::max(height(), 1)));
  camera_.zoom(std::pow(kZoomPerWheelNotch, notches), ndc, aspect());
  autoFramed_ = false;
  emit cameraChanged();
  refresh();
  event->accept();
}

}  // namespace posemls::ui
