#pragma once
// A MeshRenderer with its own OpenGL context, offscreen surface and multisampled
// framebuffer object: it draws into an image without any window. Used for headless
// screenshots, and by the viewport on platforms whose windows cannot show a
// QOpenGLWidget (Qt 6.4's "offscreen" platform crashes composing one).

#include <QImage>
#include <QSize>
#include <QString>
#include <functional>
#include <memory>

#include "viewport/handle_renderer.h"
#include "viewport/mesh_renderer.h"

class QOffscreenSurface;
class QOpenGLContext;
class QOpenGLFramebufferObject;

namespace posemls::ui {

class OffscreenRenderer {
 public:
  OffscreenRenderer();
  /// Frees the GL objects in the renderer's own context.
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Makes the context current (creating it and the renderers on first use), binds a
  /// framebuffer of `pixelSize` (kept between calls of the same size), calls `draw`
  /// with the mesh and overlay renderers, and returns the picture as an opaque RGB32 image. Whatever
  /// context was current before is current again afterwards, also on failure.
  /// Throws posemls::Error when no OpenGL 3.3 context or framebuffer can be made
  /// (saying what failed and on which platform), and whatever `draw` throws.
  QImage render(QSize pixelSize, const std::function<void(MeshRenderer&, HandleRenderer&)>& draw);

  /// "OpenGL <version>, <renderer>" once a context exists; empty before.
  QString glDescription() const;

 private:
  void makeContext();

  std::unique_ptr<QOpenGLContext> context_;
  std::unique_ptr<QOffscreenSurface> surface_;
  std::unique_ptr<QOpenGLFramebufferObject> framebuffer_;
  MeshRenderer renderer_;
  HandleRenderer handles_;
};

}  // namespace posemls::ui
