// posemls: the desktop application. Start-up only; everything else is in ui/.
//
//   posemls [FILE]                                   open FILE, or the bundled figure
//   posemls --screenshot OUT.png [--size WxH] [--frame N] [--view front|side|three-quarter]
//           [--select HANDLE[,HANDLE...]] [--gizmo move|rotate|scale] [--influence]
//           [--no-handles] [--wireframe] [FILE]      render offscreen, write OUT, exit

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QSurfaceFormat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <optional>
#include <vector>

#include "document/document.h"
#include "viewport/gl_capabilities.h"
#include "viewport/mesh_renderer.h"
#include "viewport/screenshot.h"
#include "window/main_window.h"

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
    if (!size)
      return fail(2, QString("--size '%1': expected WxH, e.g. 1280x960, each side 1 to %2")
                         .arg(parser.value("size"))
                         .arg(kMaxScreenshotSide));
    options.size = *size;
  }
  if (parser.isSet("view")) {
    const auto view = viewPresetFromName(parser.value("view").toStdString());
    if (!view) return fail(2, QString("--view '%1': expected front, side or three-quarter").arg(parser.value("view")));
    options.view = *view;
  }
  options.render.wireframe = parser.isSet("wireframe");
  options.render.influence = parser.isSet("influence");
  options.handles = !parser.isSet("no-handles");
  std::optional<double> frame;
  if (parser.isSet("frame")) {
    bool ok = false;
    frame = parser.value("frame").toDouble(&ok);
    if (!ok || !std::isfinite(*frame)) return fail(2, QString("--frame '%1': expected a number").arg(parser.value("frame")));
  }
  if (parser.isSet("gizmo")) {
    const QString kind = parser.value("gizmo");
    if (kind == "move") options.gizmo = GizmoKind::Translate;
    else if (kind == "rotate")
      options.gizmo = GizmoKind::Rotate;
    else if (kind == "scale")
      options.gizmo = GizmoKind::Scale;
    else
      return fail(2, QString("--gizmo '%1': expected move, rotate or scale").arg(kind));
  }
  try {
    Document document;
    if (!file.isEmpty()) document.open(file);
    else if (QFileInfo::exists(QStringLiteral(POSEMLS_EXAMPLE_PROJECT)))
      document.open(QStringLiteral(POSEMLS_EXAMPLE_PROJECT));
    else
      document.openFigure();
    if (frame) document.setCurrentFrame(*frame);
    if (parser.isSet("select")) {
      std::vector<int> selection;
      for (const QString& name : parser.value("select").split(',', Qt::SkipEmptyParts)) {
        const int index = document.rig().find(name.trimmed().toStdString());
        if (index < 0) return fail(2, QString("--select: no handle '%1' in the rig").arg(name));
        selection.push_back(index);
      }
      document.setSelection(selection);
    }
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
  parser.addPositionalArgument("file", "A mesh to open (.obj .ply .off .stl .gltf .glb); the example figure if none.", "[FILE]");
  parser.addOption({"screenshot", "Render FILE offscreen to <image> (.png, .jpg) and exit.", "image"});
  parser.addOption({"size", "Screenshot size, e.g. 1280x960 (the default).", "WxH"});
  parser.addOption({"view", "Screenshot view: front, side or three-quarter (the default).", "view"});
  parser.addOption({"wireframe", "Draw the screenshot's triangle edges."});
  parser.addOption({"frame", "Screenshot at this frame of the project's clip (default: its current frame).", "N"});
  parser.addOption({"select", "Screenshot with these handles selected (comma-separated names).", "handles"});
  parser.addOption({"gizmo", "Screenshot with a gizmo on the last selected handle: move, rotate or scale.", "kind"});
  parser.addOption({"influence", "Screenshot coloured by the last selected handle's weight (a heat map)."});
  parser.addOption({"no-handles", "Screenshot without the rig's handles."});
  parser.process(app);

  const QStringList files = parser.positionalArguments();
  if (files.size() > 1) return fail(2, "at most one FILE may be given");
  const QString file = files.value(0);
  if (parser.isSet("screenshot")) return runScreenshot(parser, file);  // one picture: always 4x multisampled
  for (const char* option : {"size", "view", "wireframe", "frame", "select", "gizmo", "influence", "no-handles"}) {
    if (parser.isSet(option)) return fail(2, QString("--%1 applies to --screenshot only").arg(option));
  }

  posemls::ui::applyRendererChoicesAtStart();  // before the window: a view's samples are fixed when it is made
  posemls::ui::MainWindow window;
  window.show();
  window.openStartupFile(file);
  return app.exec();
}
