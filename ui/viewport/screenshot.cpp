#include "viewport/screenshot.h"

#include <QFileInfo>
#include <QImageWriter>
#include <QRegularExpression>
#include <QSaveFile>
#include <string>

#include "document/display_state.h"
#include "document/document.h"
#include "document/weights_service.h"
#include "posemls/base/errors.h"
#include "viewport/offscreen_renderer.h"
#include "viewport/overlay_scene.h"

namespace posemls::ui {

std::optional<QSize> parseImageSize(QStringView text) {
  static const QRegularExpression pattern(QStringLiteral("^([0-9]{1,5})[xX]([0-9]{1,5})$"));
  const QRegularExpressionMatch match = pattern.match(text.toString());
  if (!match.hasMatch()) return std::nullopt;
  const QSize size(match.capturedView(1).toInt(), match.capturedView(2).toInt());
  if (size.width() < 1 || size.height() < 1 || size.width() > kMaxScreenshotSide || size.height() > kMaxScreenshotSide) {
    return std::nullopt;
  }
  return size;
}

QImage renderScreenshot(const Document& document, const ScreenshotOptions& options) {
  const QSize size = options.size;
  if (size.width() < 1 || size.height() < 1 || size.width() > kMaxScreenshotSide || size.height() > kMaxScreenshotSide) {
    throw Error("screenshot: size " + std::to_string(size.width()) + "x" + std::to_string(size.height()) + " is outside 1x1 to " +
                std::to_string(kMaxScreenshotSide) + "x" + std::to_string(kMaxScreenshotSide));
  }
  OrbitCamera camera;
  camera.setView(options.view, document.characterForward());
  camera.frame(boundingBox(document.display().positions()), float(size.width()) / float(size.height()));
  OverlayScene overlay;
  if (options.handles) {
    HandleHighlight highlight;
    highlight.selection = document.selection();
    addHandles(overlay, document.rig(), document.globals(), highlight);
  }
  const int active = document.activeHandle();
  if (options.gizmo && active >= 0) {
    const Eigen::Vector3f pivot = document.globals()[std::size_t(active)] * document.rig().handles[std::size_t(active)].head;
    const GizmoFrame frame = makeGizmoFrame(pivot, transformAxes(document.rig(), document.globals(), active, options.gizmoSpace),
                                            camera, float(size.height()));
    addGizmo(overlay, *options.gizmo, frame, camera, GizmoPart::None);
  }
  OffscreenRenderer offscreen;
  return offscreen.render(size, [&](MeshRenderer& renderer, HandleRenderer& handles) {
    renderer.setMesh(document.display().positions(), document.display().normals(), document.restMesh().triangles);
    if (options.render.influence) renderer.setInfluence(document.weights().influence(active));
    renderer.render(camera, size, options.render);
    handles.render(camera, size, overlay);
  });
}

void saveImage(const QImage& image, const QString& path) {
  const std::string name = path.toStdString();
  const QByteArray format = QFileInfo(path).suffix().toLower().toLatin1();
  if (!QImageWriter::supportedImageFormats().contains(format)) {
    throw Error("cannot write '" + name + "': unknown image format '" + format.toStdString() + "' (use .png or .jpg)");
  }
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) {
    throw Error("cannot write '" + name + "': " + file.errorString().toStdString());
  }
  QImageWriter writer(&file, format);
  if (!writer.write(image)) {
    file.cancelWriting();
    throw Error("cannot write '" + name + "': " + writer.errorString().toStdString());
  }
  if (!file.commit()) throw Error("cannot write '" + name + "': " + file.errorString().toStdString());
}

}  // namespace posemls::ui
