// Headless screenshots: the default scene rendered in-process and by `posemls
// --screenshot`, checked by pixel statistics. The PNGs stay under
// build/.../test-output/gui_screenshot/ as artifacts.

#include <gtest/gtest.h>

#include <QFile>
#include <QProcess>
#include <algorithm>
#include <cmath>
#include <vector>

#include "document/document.h"
#include "gui_test_support.h"
#include "posemls/base/errors.h"
#include "viewport/screenshot.h"

namespace posemls::ui {
namespace {

struct RunResult {
  int exitCode = -1;
  QString output;  // stdout and stderr
};

RunResult runApp(const QStringList& arguments) {
  QProcess process;
  process.setProcessChannelMode(QProcess::MergedChannels);
  process.start(POSEMLS_GUI_APP, arguments);
  RunResult result;
  if (!process.waitForFinished(900000)) {  // generous: the figure is slow to make in sanitizer builds
    process.kill();
    result.output = "timed out";
    return result;
  }
  result.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
  result.output = QString::fromLocal8Bit(process.readAll());
  return result;
}

float luminance(QRgb c) { return (0.2126f * qRed(c) + 0.7152f * qGreen(c) + 0.0722f * qBlue(c)) / 255.0f; }

// The pixels where `scene` differs from `background` (the same view without a mesh).
struct Coverage {
  int inside = 0;  ///< differing pixels in the middle half of the image
  int insideTotal = 0;
  int border = 0;                 ///< differing pixels on the image's outer edge
  std::vector<float> luminances;  ///< of every differing pixel
};

Coverage coverage(const QImage& scene, const QImage& background) {
  Coverage c;
  const int w = scene.width(), h = scene.height();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool differs = test::colorDistance(scene.pixel(x, y), background.pixel(x, y)) > 12;
      const bool middle = x >= w / 4 && x < 3 * w / 4 && y >= h / 4 && y < 3 * h / 4;
      c.insideTotal += middle;
      if (!differs) continue;
      c.inside += middle;
      c.border += x == 0 || y == 0 || x == w - 1 || y == h - 1;
      c.luminances.push_back(luminance(scene.pixel(x, y)));
    }
  }
  return c;
}

float percentile(std::vector<float> values, float q) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0f : values[std::size_t(q * float(values.size() - 1))];
}

class Screenshot : public testing::Test {
 protected:
  static void SetUpTestSuite() { outputDir_ = test::scratchDir("gui_screenshot"); }
  static QString output(const std::string& name) { return toQString(outputDir_ / name); }
  static inline std::filesystem::path outputDir_;
};

TEST_F(Screenshot, ParsesSizes) {
  EXPECT_EQ(parseImageSize(u"1280x960"), QSize(1280, 960));
  EXPECT_EQ(parseImageSize(u"64X48"), QSize(64, 48));
  EXPECT_EQ(parseImageSize(u"0x10"), std::nullopt);
  EXPECT_EQ(parseImageSize(u"10x"), std::nullopt);
  EXPECT_EQ(parseImageSize(u"-5x10"), std::nullopt);
  EXPECT_EQ(parseImageSize(u"99999x10"), std::nullopt);
  EXPECT_EQ(parseImageSize(u"1280 x 960"), std::nullopt);
}

TEST_F(Screenshot, TheDefaultSceneShowsAShadedFigureInFrame) {
  POSEMLS_REQUIRE_OPENGL();
  Document figure;
  figure.openFigure();
  Document empty;
  ScreenshotOptions options;
  options.size = QSize(640, 480);
  options.render.ground = false;  // compare the figure alone with the bare background
  const QImage scene = renderScreenshot(figure, options);
  const QImage background = renderScreenshot(empty, options);
  ASSERT_EQ(scene.size(), options.size);
  ASSERT_EQ(background.size(), options.size);
  saveImage(scene, output("figure_no_ground.png"));

  const Coverage c = coverage(scene, background);
  EXPECT_GT(c.inside, c.insideTotal / 5) << "a good part of the middle is figure";
  EXPECT_LT(c.luminances.size(), std::size_t(scene.width() * scene.height() * 0.7)) << "the figure does not fill the view";
  EXPECT_EQ(c.border, 0) << "the whole figure is framed, none of it cut by the image edge";
  const float spread = percentile(c.luminances, 0.9f) - percentile(c.luminances, 0.1f);
  EXPECT_GT(spread, 0.12f) << "the figure is shaded, not one flat colour";
  EXPECT_GT(percentile(c.luminances, 0.5f), 0.35f) << "the clay is light against the dark background";
  EXPECT_LT(percentile(c.luminances, 0.99f), 0.999f) << "highlights are not blown out";
}

TEST_F(Screenshot, TheGroundAndWireframeAddDetail) {
  POSEMLS_REQUIRE_OPENGL();
  Document figure;
  figure.openFigure();
  ScreenshotOptions options;
  options.size = QSize(800, 600);
  const QImage plain = renderScreenshot(figure, options);
  saveImage(plain, output("figure_three_quarter.png"));
  options.render.wireframe = true;
  const QImage wire = renderScreenshot(figure, options);
  saveImage(wire, output("figure_wireframe.png"));
  int changed = 0;
  for (int y = 0; y < plain.height(); ++y) {
    for (int x = 0; x < plain.width(); ++x) changed += test::colorDistance(plain.pixel(x, y), wire.pixel(x, y)) > 20;
  }
  EXPECT_GT(changed, 2000) << "the wireframe draws edges over the figure";
  options.render.wireframe = false;
  options.render.ground = false;
  const QImage bare = renderScreenshot(figure, options);
  EXPECT_NE(bare, plain) << "the ground grid is drawn";
}

TEST_F(Screenshot, EveryViewFramesTheFigure) {
  POSEMLS_REQUIRE_OPENGL();
  Document figure;
  figure.openFigure();
  Document empty;
  for (const auto& [name, view] : {std::pair{"front", ViewPreset::Front}, std::pair{"side", ViewPreset::Side}}) {
    ScreenshotOptions options;
    options.size = QSize(480, 480);
    options.view = view;
    saveImage(renderScreenshot(figure, options), output(std::string("figure_") + name + ".png"));
    options.render.ground = false;
    const Coverage c = coverage(renderScreenshot(figure, options), renderScreenshot(empty, options));
    EXPECT_EQ(c.border, 0) << name;
    EXPECT_GT(c.inside, c.insideTotal / 10) << name;
  }
}

int saturatedPixels(const QImage& image) {
  int count = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb c = image.pixel(x, y);
      count += std::max({qRed(c), qGreen(c), qBlue(c)}) - std::min({qRed(c), qGreen(c), qBlue(c)}) > 40;
    }
  }
  return count;
}

TEST_F(Screenshot, TheExampleShowsTheFigureWithItsHandles) {
  POSEMLS_REQUIRE_OPENGL();
  Document example;
  example.open(QStringLiteral(POSEMLS_EXAMPLE_PROJECT));
  ScreenshotOptions options;
  options.size = QSize(640, 480);
  const QImage withHandles = renderScreenshot(example, options);
  saveImage(withHandles, output("example_handles.png"));
  options.handles = false;
  const QImage bare = renderScreenshot(example, options);
  saveImage(bare, output("example_no_handles.png"));
  options.render.ground = false;
  Document empty;
  const Coverage c = coverage(renderScreenshot(example, options), renderScreenshot(empty, options));
  EXPECT_GT(c.inside, c.insideTotal / 10) << "the figure is in the picture";
  EXPECT_EQ(c.border, 0);
  // The handles are drawn in their side colours (left blue, right red, centre yellow) over the clay.
  const int handlesPixels = saturatedPixels(withHandles) - saturatedPixels(bare);
  EXPECT_GT(handlesPixels, 1500) << "coloured handles over the figure";
  int changed = 0;
  for (int y = 0; y < bare.height(); ++y) {
    for (int x = 0; x < bare.width(); ++x) changed += test::colorDistance(bare.pixel(x, y), withHandles.pixel(x, y)) > 20;
  }
  EXPECT_LT(changed, bare.width() * bare.height() / 5) << "the handles do not cover the figure";
}

TEST_F(Screenshot, TheSelectionGizmoAndInfluenceAreDrawn) {
  POSEMLS_REQUIRE_OPENGL();
  Document example;
  example.open(QStringLiteral(POSEMLS_EXAMPLE_PROJECT));
  example.setSelection({example.rig().find("upper_arm.L")});
  ScreenshotOptions options;
  options.size = QSize(640, 480);
  const QImage selected = renderScreenshot(example, options);
  options.gizmo = GizmoKind::Rotate;
  const QImage gizmo = renderScreenshot(example, options);
  saveImage(gizmo, output("example_gizmo.png"));
  EXPECT_NE(selected, gizmo);
  options.gizmo.reset();
  options.handles = false;
  options.render.influence = true;
  const QImage influence = renderScreenshot(example, options);
  saveImage(influence, output("example_influence.png"));
  options.render.influence = false;
  EXPECT_GT(saturatedPixels(influence), saturatedPixels(renderScreenshot(example, options)) + 5000)
      << "the heat map colours the mesh";
}

TEST_F(Screenshot, TheExecutableRendersAChosenFrame) {
  POSEMLS_REQUIRE_OPENGL();
  const QString at0 = output("cli_frame0.png"), at20 = output("cli_frame20.png"), gizmo = output("cli_gizmo.png");
  RunResult run = runApp({"--screenshot", at0, "--size", "320x240", "--frame", "0"});
  ASSERT_EQ(run.exitCode, 0) << run.output.toStdString();
  run = runApp({"--screenshot", at20, "--size", "320x240", "--frame", "20"});
  ASSERT_EQ(run.exitCode, 0) << run.output.toStdString();
  EXPECT_NE(QImage(at0), QImage(at20)) << "the wave is at another place";
  run = runApp({"--screenshot", gizmo, "--size", "320x240", "--select", "forearm.L", "--gizmo", "rotate"});
  ASSERT_EQ(run.exitCode, 0) << run.output.toStdString();
  run = runApp({"--screenshot", gizmo, "--select", "nobody"});
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_TRUE(run.output.contains("nobody")) << run.output.toStdString();
  run = runApp({"--screenshot", gizmo, "--frame", "soon"});
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_TRUE(run.output.contains("--frame")) << run.output.toStdString();
}

TEST_F(Screenshot, RejectsSizesItCannotRender) {
  Document figure;
  ScreenshotOptions options;
  options.size = QSize(0, 10);
  try {
    renderScreenshot(figure, options);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0x10"), std::string::npos) << e.what();
  }
}

TEST_F(Screenshot, SaveImageNamesTheFileOnFailure) {
  QImage image(4, 4, QImage::Format_RGB32);
  image.fill(Qt::gray);
  try {
    saveImage(image, "/nonexistent/folder/shot.png");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/shot.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(saveImage(image, output("shot.unknownformat")), Error);
}

TEST_F(Screenshot, TheExecutableWritesAPictureAndExitsZero) {
  POSEMLS_REQUIRE_OPENGL();
  const QString path = output("cli_default.png");
  const RunResult run = runApp({"--screenshot", path, "--size", "640x400", "--view", "three-quarter"});
  ASSERT_EQ(run.exitCode, 0) << run.output.toStdString();
  const QImage image(path);
  ASSERT_FALSE(image.isNull()) << "a readable PNG at " << path.toStdString();
  EXPECT_EQ(image.size(), QSize(640, 400));
  const QRgb corner = image.pixel(1, 1);
  int differing = 0;
  for (int y = 150; y < 250; ++y) {
    for (int x = 270; x < 370; ++x) differing += test::colorDistance(image.pixel(x, y), corner) > 30;
  }
  EXPECT_GT(differing, 2000) << "the figure is in the middle";
}

TEST_F(Screenshot, TheExecutableOpensAMeshFile) {
  POSEMLS_REQUIRE_OPENGL();
  const QString mesh = test::writeTextFile(outputDir_ / "tri.obj", test::triangleObj());
  const QString path = output("cli_triangle.png");
  const RunResult run = runApp({"--screenshot", path, "--size", "200x150", "--view", "front", mesh});
  ASSERT_EQ(run.exitCode, 0) << run.output.toStdString();
  EXPECT_EQ(QImage(path).size(), QSize(200, 150));
}

TEST_F(Screenshot, TheExecutableFailsWithAMessage) {
  const QString path = output("never.png");
  RunResult run = runApp({"--screenshot", path, "/nonexistent/ghost.obj"});
  EXPECT_NE(run.exitCode, 0);
  EXPECT_TRUE(run.output.contains("ghost.obj")) << run.output.toStdString();
  EXPECT_FALSE(QFile::exists(path));

  run = runApp({"--screenshot", path, "--size", "huge"});
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_TRUE(run.output.contains("--size")) << run.output.toStdString();

  run = runApp({"--screenshot", path, "--view", "top"});
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_TRUE(run.output.contains("--view")) << run.output.toStdString();
}

}  // namespace
}  // namespace posemls::ui
