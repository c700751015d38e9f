#include "viewport/offscreen_renderer.h"

#include <QGuiApplication>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>
#include <string>

#include "posemls/base/errors.h"

namespace posemls::ui {

namespace {

std::string platformName() { return QGuiApplication::platformName().toStdString(); }

std::string sizeText(QSize size) { return std::to_string(size.width()) + "x" + std::to_string(size.height()); }

// Puts back the context (and surface) that was current when it was made.
class RestoreCurrentContext {
 public:
  RestoreCurrentContext() : context_(QOpenGLContext::currentContext()), surface_(context_ ? context_->surface() : nullptr) {}
  ~RestoreCurrentContext() {
    if (QOpenGLContext* now = QOpenGLContext::currentContext(); now && now != context_) now->doneCurrent();
    if (context_ && surface_) context_->makeCurrent(surface_);
  }
  RestoreCurrentContext(const RestoreCurrentContext&) = delete;
  RestoreCurrentContext& operator=(const RestoreCurrentContext&) = delete;

 private:
  QOpenGLContext* context_;
  QSurface* surface_;
};

}  // namespace

OffscreenRenderer::OffscreenRenderer() = default;

OffscreenRenderer::~OffscreenRenderer() {
  if (!context_ || !surface_) return;
  RestoreCurrentContext restore;
  if (context_->makeCurrent(surface_.get())) {
    framebuffer_.reset();
    renderer_.release();
    handles_.release();
  }
}

QString OffscreenRenderer::glDescription() const {
  if (!renderer_.isInitialized()) return {};
  return QStringLiteral("OpenGL %1, %2").arg(renderer_.glVersion(), renderer_.glRenderer());
}

void OffscreenRenderer::makeContext() {
  auto context = std::make_unique<QOpenGLContext>();
  context->setFormat(MeshRenderer::surfaceFormat());
  if (!context->create()) {
    throw Error("OpenGL: cannot create an OpenGL 3.3 context on the '" + platformName() +
                "' platform (with QT_QPA_PLATFORM=offscreen Qt needs an X display for GLX: run under xvfb-run)");
  }
  auto surface = std::make_unique<QOffscreenSurface>();
  surface->setFormat(context->format());
  surface->create();
  if (!surface->isValid() || !context->makeCurrent(surface.get())) {
    throw Error("OpenGL: cannot make an offscreen surface current on the '" + platformName() + "' platform");
  }
  context_ = std::move(context);
  surface_ = std::move(surface);
  renderer_.initialize();  // throws if the shaders do not build
  handles_.initialize();
}

QImage OffscreenRenderer::render(QSize pixelSize, const std::function<void(MeshRenderer&, HandleRenderer&)>& draw) {
  if (pixelSize.width() < 1 || pixelSize.height() < 1) throw Error("OpenGL: cannot draw a " + sizeText(pixelSize) + " image");
  RestoreCurrentContext restore;
  if (!context_) {
    makeContext();
  } else if (!context_->makeCurrent(surface_.get())) {
    throw Error("OpenGL: cannot make the offscreen context current again");
  } else if (!renderer_.isInitialized() || !handles_.isInitialized()) {
    renderer_.initialize();  // failed before: throws its message again
    handles_.initialize();
  }
  if (!framebuffer_ || framebuffer_->size() != pixelSize) {
    framebuffer_.reset();
    QOpenGLFramebufferObjectFormat format;
    format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
    format.setSamples(MeshRenderer::surfaceFormat().samples());
    auto framebuffer = std::make_unique<QOpenGLFramebufferObject>(pixelSize, format);
    if (!framebuffer->isValid()) throw Error("OpenGL: cannot create a " + sizeText(pixelSize) + " framebuffer");
    framebuffer_ = std::move(framebuffer);
  }
  if (!framebuffer_->bind()) throw Error("OpenGL: cannot bind the " + sizeText(pixelSize) + " framebuffer");
  draw(renderer_, handles_);
  QImage image = framebuffer_->toImage();  // resolves the multisampling
  framebuffer_->release();
  if (image.isNull()) throw Error("OpenGL: reading the " + sizeText(pixelSize) + " framebuffer back failed");
  return image.convertToFormat(QImage::Format_RGB32);
}

}  // namespace posemls::ui
