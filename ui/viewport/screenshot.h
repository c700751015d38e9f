#pragma once
// Headless pictures of the document: the same MeshRenderer as the viewport, drawn into
// a multisampled framebuffer object of an offscreen surface, so no window is needed
// (QT_QPA_PLATFORM=offscreen works wherever the platform can make a GL context).

#include <QImage>
#include <QSize>
#include <QString>
#include <QStringView>
#include <optional>

#include "tools/transform_math.h"
#include "viewport/camera.h"
#include "viewport/gizmo.h"
#include "viewport/mesh_renderer.h"

namespace posemls::ui {

class Document;

struct ScreenshotOptions {
  QSize size{1280, 960};                       ///< image size in pixels
  ViewPreset view = ViewPreset::ThreeQuarter;  ///< camera direction; the mesh is framed in it
  RenderOptions render;                        ///< wireframe, ground, influence (of the active handle)
  bool handles = true;                         ///< draw the rig's handles over the mesh
  std::optional<GizmoKind> gizmo;              ///< draw this gizmo on the active handle
  TransformSpace gizmoSpace = TransformSpace::Local;
};

/// The largest width or height renderScreenshot accepts.
constexpr int kMaxScreenshotSide = 8192;

/// Parses "WxH" (e.g. "1920x1080") into a size with both sides in [1, kMaxScreenshotSide];
/// nullopt for anything else.
std::optional<QSize> parseImageSize(QStringView text);

/// Renders the document's displayed mesh (with its handles, the selection highlighted,
/// and a gizmo on the active handle if asked) in its own offscreen OpenGL context (the
/// application must exist; any current context is restored afterwards). Returns an
/// opaque RGB32 image of options.size. Throws posemls::Error when no OpenGL 3.3
/// context or framebuffer can be made, saying what failed and on which platform.
QImage renderScreenshot(const Document& document, const ScreenshotOptions& options);

/// Writes `image` to `path` in the format its extension names (.png, .jpg, ...),
/// atomically (QSaveFile). Throws posemls::Error naming the file on failure.
void saveImage(const QImage& image, const QString& path);

}  // namespace posemls::ui
