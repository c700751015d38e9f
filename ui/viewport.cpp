#include "viewport.h"

#include <QGuiApplication>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLWidget>
#include <QPainter>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <cmath>
#include <exception>

#include "document.h"
#include "offscreen_renderer.h"
#include "posemls/errors.h"

namespace posemls::ui {

namespace {

constexpr float kOrbitRadiansPerPixel = 0.008f;
constexpr float kZoomPerWheelNotch = 0.85f;  // distance factor per 15-degree wheel step

}  // namespace

// The QOpenGLWidget path: a child filling the viewport, transparent to the mouse so the
// viewport gets the input; it owns the renderer of its context and asks the viewport
// to draw.
class Viewport::Canvas : public QOpenGLWidget {
 public:
  explicit Canvas(Viewport& owner) : QOpenGLWidget(&owner), owner_(owner) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
    setFocusPolicy(Qt::NoFocus);
  }

  ~Canvas() override {
    // Free the GL objects now: the context outlives this part of the object, and its
    // aboutToBeDestroyed must not call back into it.
    QObject::disconnect(contextConnection_);
    if (renderer_.isInitialized()) releaseGl();
  }

  QString glDescription() const {
    return renderer_.isInitialized() ? tr("OpenGL %1, %2").arg(renderer_.glVersion(), renderer_.glRenderer()) : QString();
  }

 protected:
  void initializeGL() override {
    try {
      renderer_.initialize();
      owner_.meshDirty_ = true;
      // The context is replaced when the widget moves to another top-level window.
      QObject::disconnect(contextConnection_);
      contextConnection_ = connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] { releaseGl(); });
    } catch (const std::exception& e) {
      owner_.reportFailure(QString::fromStdString(e.what()));
    }
  }

  void paintGL() override {
    if (!renderer_.isInitialized() || owner_.failed_) return;
    owner_.drawFrame(renderer_, owner_.pixelSize());
  }

 private:
  void releaseGl() {
    makeCurrent();
    renderer_.release();
    doneCurrent();
  }

  Viewport& owner_;
  MeshRenderer renderer_;
  QMetaObject::Connection contextConnection_;
};

bool Viewport::platformSupportsOpenGlWidget() {
  const QString platform = QGuiApplication::platformName();
  return platform != "offscreen" && platform != "minimal" && platform != "vnc" && platform != "linuxfb";
}

Viewport::Viewport(Document& document, QWidget* parent) : QWidget(parent), document_(document) {
  setFocusPolicy(Qt::StrongFocus);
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
  connect(&document_, &Document::positionsChanged, this, &Viewport::markPositionsChanged);
}

Viewport::~Viewport() = default;

QString Viewport::glDescription() const {
  return canvas_ ? canvas_->glDescription() : offscreen_->glDescription();
}

QSize Viewport::pixelSize() const {
  const qreal ratio = devicePixelRatioF();
  return {std::max(1, int(std::lround(width() * ratio))), std::max(1, int(std::lround(height() * ratio)))};
}

float Viewport::aspect() const { return height() > 0 ? float(width()) / float(height()) : 4.0f / 3.0f; }

void Viewport::redraw() {
  if (canvas_) canvas_->update();
  else update();
}

void Viewport::frameAll() {
  camera_.frame(boundingBox(document_.positions()), aspect());
  autoFramed_ = true;
  emit cameraChanged();
  redraw();
}

void Viewport::showView(ViewPreset preset) {
  camera_.setView(preset);
  frameAll();
}

void Viewport::setWireframe(bool on) {
  if (on == options_.wireframe) return;
  options_.wireframe = on;
  emit wireframeChanged(on);
  redraw();
}

void Viewport::markMeshChanged() {
  meshDirty_ = true;
  frameAll();
}

void Viewport::markPositionsChanged() {
  positionsDirty_ = true;
  redraw();
}

void Viewport::drawFrame(MeshRenderer& renderer, QSize pixelSize) {
  try {
    if (meshDirty_) {
      renderer.setMesh(document_.positions(), document_.normals(), document_.restMesh().triangles);
      meshDirty_ = positionsDirty_ = false;
    } else if (positionsDirty_) {
      renderer.setPositions(document_.positions(), document_.normals());
      positionsDirty_ = false;
    }
    renderer.render(camera_, pixelSize, options_);
  } catch (const std::exception& e) {
    reportFailure(QString::fromStdString(e.what()));
  }
}

QImage Viewport::drawOffscreen() {
  if (failed_) return {};
  try {
    QImage image = offscreen_->render(pixelSize(), [this](MeshRenderer& renderer) { drawFrame(renderer, pixelSize()); });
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
  QMetaObject::invokeMethod(this, [this, message] { emit renderingFailed(message); }, Qt::QueuedConnection);
}

void Viewport::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (autoFramed_) {
    camera_.frame(boundingBox(document_.positions()), aspect());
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
  QWidget::mousePressEvent(event);
}

void Viewport::mouseMoveEvent(QMouseEvent* event) {
  if (drag_ == Drag::None) {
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
  redraw();
}

void Viewport::mouseReleaseEvent(QMouseEvent* event) {
  if (drag_ != Drag::None && !(event->buttons() & (Qt::MiddleButton | Qt::LeftButton))) {
    drag_ = Drag::None;
    unsetCursor();
    event->accept();
    return;
  }
  QWidget::mouseReleaseEvent(event);
}

void Viewport::wheelEvent(QWheelEvent* event) {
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
  redraw();
  event->accept();
}

}  // namespace posemls::ui
