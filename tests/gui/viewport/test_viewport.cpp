// The viewport: simulated mouse input moves the camera as documented, Home frames,
// and the widget really draws the mesh (OpenGL through the offscreen platform).

#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTest>
#include <QWheelEvent>
#include <QWindow>

#include "document/display_state.h"
#include "document/document.h"
#include "gui_test_support.h"
#include "viewport/viewport.h"
#include "window/main_window.h"

namespace posemls::ui {
namespace {

class ViewportTest : public testing::Test {
 protected:
  void SetUp() override {
    window_.setErrorReporter([this](const QString&, const QString& message) { errors_ << message; });
    window_.resize(800, 600);
    window_.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window_));
    window_.activateWindow();  // shortcuts need the active window
    ASSERT_TRUE(QTest::qWaitForWindowActive(&window_));
    // A figure-sized ball: quick to make in every build type.
    window_.document().setMesh(test::uvSphere(48, 96, 0.9f, Eigen::Vector3f(0.0f, 0.9f, 0.0f)), {}, "ball");
  }
  void TearDown() override { EXPECT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString(); }

  Viewport& viewport() { return window_.viewport(); }
  QPoint centre() { return viewport().rect().center(); }

  void wheel(QPoint at, int angle) {
    QWheelEvent event(at, viewport().mapToGlobal(at), QPoint(), QPoint(0, angle), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase,
                      false);
    QApplication::sendEvent(&viewport(), &event);
  }

  void drag(Qt::MouseButton button, Qt::KeyboardModifiers modifiers, QPoint from, QPoint to) {
    QTest::mousePress(&viewport(), button, modifiers, from);
    const int steps = 5;
    for (int i = 1; i <= steps; ++i) QTest::mouseMove(&viewport(), from + (to - from) * i / steps);
    QTest::mouseRelease(&viewport(), button, modifiers, to);
  }

  MainWindow window_;
  QStringList errors_;
};

TEST_F(ViewportTest, MiddleDragOrbitsKeepingTheDistance) {
  const OrbitCamera before = viewport().camera();
  QSignalSpy moved(&viewport(), &Viewport::cameraChanged);
  drag(Qt::MiddleButton, Qt::NoModifier, centre(), centre() + QPoint(80, 30));
  const OrbitCamera& after = viewport().camera();
  EXPECT_GT(moved.count(), 0);
  EXPECT_LT(after.yaw(), before.yaw()) << "dragging right turns the camera to the left round the target";
  EXPECT_GT(after.pitch(), before.pitch()) << "dragging down looks from higher up";
  EXPECT_NEAR(after.distance(), before.distance(), 1e-5f);
  EXPECT_TRUE(after.target().isApprox(before.target()));
}

TEST_F(ViewportTest, MouseInputThroughTheWindowReachesTheViewport) {
  // Sent to the window, the press is routed to the widget under it: the viewport, not
  // the QOpenGLWidget drawing inside it.
  const OrbitCamera before = viewport().camera();
  QWindow* window = window_.windowHandle();
  ASSERT_NE(window, nullptr);
  const QPoint from = viewport().mapTo(&window_, centre());
  QTest::mousePress(window, Qt::MiddleButton, Qt::NoModifier, from);
  for (int i = 1; i <= 4; ++i) QTest::mouseMove(window, from + QPoint(15 * i, 0));
  QTest::mouseRelease(window, Qt::MiddleButton, Qt::NoModifier, from + QPoint(60, 0));
  EXPECT_LT(viewport().camera().yaw(), before.yaw());
}

TEST_F(ViewportTest, AltLeftDragOrbitsForTrackpads) {
  const OrbitCamera before = viewport().camera();
  drag(Qt::LeftButton, Qt::AltModifier, centre(), centre() - QPoint(60, 0));
  EXPECT_GT(viewport().camera().yaw(), before.yaw());
  EXPECT_NEAR(viewport().camera().distance(), before.distance(), 1e-5f);
}

TEST_F(ViewportTest, PlainLeftDragLeavesTheCameraAlone) {
  const OrbitCamera before = viewport().camera();
  drag(Qt::LeftButton, Qt::NoModifier, centre(), centre() + QPoint(60, 40));
  EXPECT_FLOAT_EQ(viewport().camera().yaw(), before.yaw());
  EXPECT_TRUE(viewport().camera().target().isApprox(before.target()));
}

TEST_F(ViewportTest, ShiftMiddleDragPans) {
  const OrbitCamera before = viewport().camera();
  drag(Qt::MiddleButton, Qt::ShiftModifier, centre(), centre() + QPoint(100, 0));
  const OrbitCamera& after = viewport().camera();
  EXPECT_FLOAT_EQ(after.yaw(), before.yaw());
  EXPECT_NEAR(after.distance(), before.distance(), 1e-5f);
  const Eigen::Vector3f moved = after.target() - before.target();
  EXPECT_GT(moved.norm(), 0.0f);
  EXPECT_LT(moved.dot(before.right()), 0.0f) << "the scene follows the cursor right, so the target moves left";
  EXPECT_NEAR(moved.dot(before.forward()), 0.0f, 1e-5f) << "panning stays in the view plane";
}

TEST_F(ViewportTest, WheelZoomsInAndOut) {
  const float start = viewport().camera().distance();
  wheel(centre(), 120);
  const float in = viewport().camera().distance();
  EXPECT_LT(in, start);
  wheel(centre(), -240);
  EXPECT_GT(viewport().camera().distance(), in);
  EXPECT_GT(viewport().camera().distance(), start);
}

TEST_F(ViewportTest, WheelZoomsTowardsTheCursor) {
  const OrbitCamera before = viewport().camera();
  wheel(QPoint(viewport().width() - 10, viewport().height() / 2), 120);  // near the right edge
  const Eigen::Vector3f moved = viewport().camera().target() - before.target();
  EXPECT_GT(moved.dot(before.right()), 0.0f) << "the target moves towards the point under the cursor";
}

TEST_F(ViewportTest, HomeFramesAgainAfterZooming) {
  const OrbitCamera framed = viewport().camera();
  for (int i = 0; i < 6; ++i) wheel(centre() + QPoint(120, 50), 120);
  ASSERT_LT(viewport().camera().distance(), 0.6f * framed.distance());
  QTest::keyClick(&window_, Qt::Key_Home);
  EXPECT_NEAR(viewport().camera().distance(), framed.distance(), 1e-3f * framed.distance());
  EXPECT_TRUE(viewport().camera().target().isApprox(framed.target(), 1e-4f));
}

TEST_F(ViewportTest, WireframeFollowsTheViewMenuAction) {
  EXPECT_FALSE(viewport().wireframe());
  QTest::keyClick(&window_, Qt::Key_W, Qt::ControlModifier | Qt::ShiftModifier);
  EXPECT_TRUE(viewport().wireframe());
  viewport().setWireframe(false);
  EXPECT_FALSE(viewport().wireframe());
}

TEST_F(ViewportTest, DrawsTheMeshOverTheBackground) {
  POSEMLS_REQUIRE_OPENGL();
  const QImage image = viewport().grabFramebuffer();
  ASSERT_FALSE(image.isNull());
  EXPECT_FALSE(viewport().glDescription().isEmpty());
  EXPECT_EQ(viewport().usesOpenGlWidget(), Viewport::platformSupportsOpenGlWidget())
      << "a QOpenGLWidget where the platform shows one, the offscreen fallback elsewhere";
  const QRgb corner = image.pixel(2, 2);
  int differing = 0, total = 0;
  for (int y = image.height() / 3; y < 2 * image.height() / 3; ++y) {
    for (int x = image.width() / 3; x < 2 * image.width() / 3; ++x, ++total) {
      if (test::colorDistance(image.pixel(x, y), corner) > 30) ++differing;
    }
  }
  EXPECT_GT(differing, total / 5) << "the middle of the view shows the mesh";
}

TEST_F(ViewportTest, StreamsDeformedPositions) {
  POSEMLS_REQUIRE_OPENGL();
  const QImage rest = viewport().grabFramebuffer();
  std::vector<Eigen::Vector3f> moved = window_.document().restMesh().positions;
  const Eigen::Vector3f centreOfBox = boundingBox(moved).center();
  for (auto& p : moved) p = centreOfBox + 0.5f * (p - centreOfBox);  // shrink to half size
  window_.document().display().setDisplayedPositions(moved);
  const QImage posed = viewport().grabFramebuffer();
  ASSERT_EQ(rest.size(), posed.size());
  int changed = 0;
  for (int y = 0; y < rest.height(); y += 2) {
    for (int x = 0; x < rest.width(); x += 2) changed += test::colorDistance(rest.pixel(x, y), posed.pixel(x, y)) > 30;
  }
  EXPECT_GT(changed, 500) << "the streamed positions are drawn";
}

}  // namespace
}  // namespace posemls::ui
