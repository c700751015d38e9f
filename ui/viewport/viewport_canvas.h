#pragma once
// Viewport's QOpenGLWidget path (included by viewport.cpp only): a child filling the
// viewport, transparent to the mouse so the viewport gets the input; it owns the renderers
// of its context and asks the viewport to draw.

#include <QOpenGLContext>
#include <QOpenGLWidget>
#include <exception>

#include "viewport/handle_renderer.h"
#include "viewport/mesh_renderer.h"
#include "viewport/viewport.h"

namespace posemls::ui {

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
    if (renderer_.isInitialized() || handles_.isInitialized()) releaseGl();
  }

  QString glDescription() const {
    return renderer_.isInitialized() ? tr("OpenGL %1, %2").arg(renderer_.glVersion(), renderer_.glRenderer()) : QString();
  }

 protected:
  void initializeGL() override {
    try {
      renderer_.initialize();
      handles_.initialize();
      owner_.meshDirty_ = true;
      // The context is replaced when the widget moves to another top-level window.
      QObject::disconnect(contextConnection_);
      contextConnection_ = connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] { releaseGl(); });
    } catch (const std::exception& e) {
      owner_.reportFailure(QString::fromStdString(e.what()));
    }
  }

  void paintGL() override {
    if (!renderer_.isInitialized() || !handles_.isInitialized() || owner_.failed_) return;
    owner_.drawFrame(renderer_, handles_, owner_.pixelSize());
  }

 private:
  void releaseGl() {
    makeCurrent();
    renderer_.release();
    handles_.release();
    doneCurrent();
  }

  Viewport& owner_;
  MeshRenderer renderer_;
  HandleRenderer handles_;
  QMetaObject::Connection contextConnection_;
};

}  // namespace posemls::ui
