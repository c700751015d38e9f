#include "screenshot.h"

#include <QFileInfo>
#include <QImageWriter>
#include <QRegularExpression>
#include <QSaveFile>
#include <string>

#include "document.h"
#include "offscreen_renderer.h"
#include "posemls/errors.h"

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
    throw Error("screenshot: size " + std::to_string(size.width()) + "x" + std::to_string(size.height()) +
                " is outside 1x1 to " + std::to_string(kMaxScreenshotSide) + "x" + std::to_string(kMaxScreenshotSide));
  }
  OrbitCamera camera;
  camera.setView(options.view);
  camera.frame(boundingBox(document.positions()), float(size.width()) / float(size.height()));
  OffscreenRenderer offscreen;
  return offscreen.render(size, [&](MeshRenderer& renderer) {
    renderer.setMesh(document.positions(), document.normals(), document.restMesh().triangles);
    renderer.render(camera, size, options.render);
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
