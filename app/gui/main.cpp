// posemls: the desktop application. Start-up only; everything else is in ui/.
//
//   posemls [FILE]                                   open FILE, or the bundled figure
//   posemls --screenshot OUT.png [--size WxH] [--view front|side|three-quarter] [FILE]
//                                                    render offscreen, write OUT, exit

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QSurfaceFormat>
#include <cstdio>
#include <cstring>
#include <exception>

#include "document.h"
#include "main_window.h"
#include "mesh_renderer.h"
#include "screenshot.h"

namespace {

int fail(int code, const QString& message) {
  std::fprintf(stderr, "posemls: %s\n", qPrintable(message));
  return code;
}

int runScreenshot(const QCommandLineParser& parser, const QString& file) {
  using namespace posemls::ui;
  ScreenshotOptions options;
  if (parser.isSet("size")) {
    const auto size = parseImageSize(parser.value("size"));
    if (!size) return fail(2, QString("--size '%1': expected WxH, e.g. 1280x960, each side 1 to %2")
                                  .arg(parser.value("size")).arg(kMaxScreenshotSide));
    options.size = *size;
  }
  if (parser.isSet("view")) {
    const auto view = viewPresetFromName(parser.value("view").toStdString());
    if (!view) return fail(2, QString("--view '%1': expected front, side or three-quarter").arg(parser.value("view")));
    options.view = *view;
  }
  options.render.wireframe = parser.isSet("wireframe");
  try {
    Document document;
    if (!file.isEmpty()) document.open(file);
    else if (QFileInfo::exists(QStringLiteral(POSEMLS_EXAMPLE_PROJECT))) document.open(QStringLiteral(POSEMLS_EXAMPLE_PROJECT));
    else document.openFigure();
    saveImage(renderScreenshot(document, options), parser.value("screenshot"));
    return 0;
  } catch (const std::exception& e) {
    return fail(1, QString("error: %1").arg(QString::fromStdString(e.what())));
  }
}

}  // namespace

int main(int argc, char** argv) {
  // A screenshot (or the help text) needs no window: unless the caller chose a platform,
  // use the offscreen one, so it also runs without a desktop session.
  for (int i = 1; i < argc; ++i) {
    const bool windowless = std::strcmp(argv[i], "--screenshot") == 0 || std::strcmp(argv[i], "--help") == 0 ||
                            std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--version") == 0 ||
                            std::strcmp(argv[i], "-v") == 0;
    if (windowless && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  }
  QSurfaceFormat::setDefaultFormat(posemls::ui::MeshRenderer::surfaceFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("PoseMLS");
  QApplication::setApplicationName("PoseMLS");
  QApplication::setApplicationVersion(POSEMLS_VERSION);

  QCommandLineParser parser;
  parser.setApplicationDescription("Pose and animate 3D characters by moving-least-squares deformation.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("file", "A mesh to open (.obj .ply .off .stl .gltf .glb); the example figure if none.",
                               "[FILE]");
  parser.addOption({"screenshot", "Render FILE offscreen to <image> (.png, .jpg) and exit.", "image"});
  parser.addOption({"size", "Screenshot size, e.g. 1280x960 (the default).", "WxH"});
  parser.addOption({"view", "Screenshot view: front, side or three-quarter (the default).", "view"});
  parser.addOption({"wireframe", "Draw the screenshot's triangle edges."});
  parser.process(app);

  const QStringList files = parser.positionalArguments();
  if (files.size() > 1) return fail(2, "at most one FILE may be given");
  const QString file = files.value(0);
  if (parser.isSet("screenshot")) return runScreenshot(parser, file);
  if (parser.isSet("size") || parser.isSet("view") || parser.isSet("wireframe")) {
    return fail(2, "--size, --view and --wireframe apply to --screenshot only");
  }

  posemls::ui::MainWindow window;
  window.show();
  window.openStartupFile(file);
  return app.exec();
}
