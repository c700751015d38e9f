#pragma once
// A shown main window on the bundled example project (the figure with its rig, posed at
// frame 20), errors recorded instead of shown, closes never asking; and helpers to find
// handles on screen and drive the viewport with the mouse and keys.

#include <gtest/gtest.h>

#include <QApplication>
#include <QMessageBox>
#include <QTest>

#include "common/eigen_qt.h"
#include "document/document.h"
#include "document/weights_service.h"
#include "tools/pose_tool.h"
#include "viewport/gizmo.h"
#include "viewport/viewport.h"
#include "window/main_window.h"

namespace posemls::test {

class WindowFixture : public testing::Test {
 protected:
  void SetUp() override {
    window_.setErrorReporter([this](const QString& title, const QString& message) { errors_ << title + ": " + message; });
    window_.setSaveQuestion([](const QString&) { return QMessageBox::Discard; });
    // A file changed on disk unexpectedly is a failure here, not a modal dialog that hangs.
    window_.setDiskChangeQuestion([this](const QString& text) {
      errors_ << "unexpected disk-change question: " + text;
      return ui::DiskChangeAnswer::KeepMine;
    });
    window_.resize(1100, 1000);  // the viewport keeps about 1100 x 700 beside the docks
    window_.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window_));
    window_.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&window_));
  }
  void TearDown() override { EXPECT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString(); }

  /// Opens the example project and waits until it is shown.
  void openExample() {
    ASSERT_TRUE(window_.openFile(QStringLiteral(POSEMLS_EXAMPLE_PROJECT)));
    ASSERT_FALSE(document().rig().handles.empty());
    QApplication::processEvents();
  }

  ui::Document& document() { return window_.document(); }
  ui::Viewport& viewport() { return window_.viewport(); }

  int handle(const char* name) {
    const int index = document().rig().find(name);
    EXPECT_GE(index, 0) << name;
    return index;
  }
  /// Where the middle of handle `index` (posed) appears in the viewport.
  QPoint handlePixel(int index) {
    const RigHandle& h = document().rig().handles[std::size_t(index)];
    const Eigen::Vector3f middle = document().globals()[std::size_t(index)] * (0.5f * (h.head + h.tail));
    return viewport().pixelOf(middle).toPoint();
  }
  void click(QPoint at, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QTest::mouseMove(&viewport(), at);
    QTest::mouseClick(&viewport(), Qt::LeftButton, modifiers, at);
  }
  void drag(QPoint from, QPoint to, int steps = 8) {
    QTest::mouseMove(&viewport(), from);
    QTest::mousePress(&viewport(), Qt::LeftButton, Qt::NoModifier, from);
    for (int i = 1; i <= steps; ++i) QTest::mouseMove(&viewport(), from + (to - from) * i / steps);
    QTest::mouseRelease(&viewport(), Qt::LeftButton, Qt::NoModifier, to);
  }
  void key(Qt::Key k, Qt::KeyboardModifiers modifiers = Qt::NoModifier) { QTest::keyClick(&viewport(), k, modifiers); }
  /// Sends a key press and release to whatever has the keyboard focus now, as a person's
  /// keyboard would (shortcuts first, then the focused widget).
  void keyToFocused(Qt::Key k, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QWidget* focused = QApplication::focusWidget();
    ASSERT_NE(focused, nullptr);
    QTest::keyClick(focused, k, modifiers);
  }
  /// Uses the Outliner dock as a person would, then gives the view the focus back by a click.
  void useADockThenTheView() {
    QWidget* outliner = window_.findChild<QWidget*>("outlinerDock");
    ASSERT_NE(outliner, nullptr);
    QTest::mouseClick(outliner, Qt::LeftButton, Qt::NoModifier, QPoint(20, 40));
    QTest::mouseClick(&viewport(), Qt::MiddleButton, Qt::NoModifier, QPoint(5, 5));
    viewport().setFocus();
    QApplication::processEvents();
  }
  /// A point on `part` of the active handle's gizmo where the hit test finds that part.
  QPoint gizmoPoint(ui::GizmoPart part) {
    const auto frame = viewport().poseTool().gizmoFrame();
    EXPECT_TRUE(frame);
    if (!frame) return {};
    for (const ui::GizmoStroke& stroke : ui::gizmoStrokes(viewport().poseTool().gizmoKind(), *frame, viewport().camera())) {
      if (stroke.part != part) continue;
      for (const auto& p : stroke.points) {
        const QPointF at = viewport().pixelOf(p);
        if (ui::hitGizmo(viewport().poseTool().gizmoKind(), *frame, viewport().camera(), ui::toEigen(at),
                         viewport().viewSize()) == part &&
            viewport().rect().contains(at.toPoint())) {
          return at.toPoint();
        }
      }
    }
    ADD_FAILURE() << "no visible point on the gizmo part";
    return {};
  }
  /// Presses on the rotate gizmo's view ring of the active handle and turns it round by
  /// `radians` (screen clockwise for positive) in `moves` mouse moves, the button still
  /// down (the drag running); returns where the pointer is.
  QPoint beginViewRingDrag(float radians, int moves = 10) {
    const QPoint from = gizmoPoint(ui::GizmoPart::RingView);
    const QPoint centre = viewport().pixelOf(viewport().poseTool().gizmoFrame()->pivot).toPoint();
    const QPoint offset = from - centre;
    const float r = std::hypot(float(offset.x()), float(offset.y())), a0 = std::atan2(float(offset.y()), float(offset.x()));
    QTest::mouseMove(&viewport(), from);
    QTest::mousePress(&viewport(), Qt::LeftButton, Qt::NoModifier, from);
    QPoint to = from;
    for (int i = 1; i <= moves; ++i) {
      const float a = a0 - radians * float(i) / float(moves);
      to = centre + QPoint(int(std::lround(r * std::cos(a))), int(std::lround(r * std::sin(a))));
      QTest::mouseMove(&viewport(), to);
    }
    return to;
  }
  /// Drags the view ring round by `radians` in ten mouse moves: one drag.
  void dragViewRing(float radians) {
    QTest::mouseRelease(&viewport(), Qt::LeftButton, Qt::NoModifier, beginViewRingDrag(radians));
  }
  /// Waits for the background weights to be ready.
  bool waitForWeights(int ms = 60000) {
    return QTest::qWaitFor([&] { return !document().weights().computing(); }, ms) && document().deformer() != nullptr;
  }
  /// Largest distance between two position sets.
  static float maxMove(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
    float m = 0.0f;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
    return m;
  }

  ui::MainWindow window_;
  QStringList errors_;
};

}  // namespace posemls::test
