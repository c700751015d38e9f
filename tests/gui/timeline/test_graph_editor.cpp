// The graph editor: its curve maths and view without a window (GraphCurves), the widget
// driven by real mouse events beside the dope sheet on one clip and undo stack
// (GraphEditor), and the dock in the main window on the example project (GraphEditorWindow).

#include <gtest/gtest.h>

#include <QAction>
#include <QComboBox>
#include <QImage>
#include <QMenu>
#include <QMenuBar>
#include <QUndoStack>
#include <QUndoView>
#include <cstdlib>

#include "docks/undo_history_dock.h"
#include "posing_fixture.h"
#include "timeline/animation_controller.h"
#include "timeline/graph_editor_dock.h"
#include "timeline/graph_editor_widget.h"
#include "timeline/playback_controller.h"
#include "timeline/timeline_dock.h"
#include "timeline_fixture.h"

namespace posemls::ui {
namespace {

using test::testClip;

/// A left-button drag with real press, move (button held) and release events.
void dragOn(QWidget& w, QPoint from, QPoint to) {
  QTest::mousePress(&w, Qt::LeftButton, Qt::NoModifier, from);
  for (int i = 1; i <= 6; ++i) {
    const QPointF at(from + (to - from) * i / 6);
    QMouseEvent move(QEvent::MouseMove, at, w.mapToGlobal(at), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &move);
  }
  QTest::mouseRelease(&w, Qt::LeftButton, Qt::NoModifier, to);
}

const GraphCurve* curveOf(const std::vector<GraphCurve>& curves, const std::string& handle, Channel channel, int c) {
  for (const GraphCurve& curve : curves)
    if (curve.handle == handle && curve.channel == channel && curve.component == c) return &curve;
  return nullptr;
}

TEST(GraphCurves, ChannelsBecomeCurvesThroughTheirKeys) {
  const Clip clip = testClip();
  const auto curves = buildGraphCurves(clip, {"arm"}, RotationOrder::XYZ);
  ASSERT_EQ(curves.size(), 8u);  // location x, y, z, rotation x, y, z, scale along, across
  const GraphCurve* x = curveOf(curves, "arm", Channel::Translation, 0);
  ASSERT_TRUE(x);
  ASSERT_EQ(x->keys.size(), 3u);
  EXPECT_DOUBLE_EQ(x->keys[1].value, 10.0);
  EXPECT_EQ(x->label(), "arm: location X");
  // Rotation about Z by 0.05 rad per frame: the Z angle curve reads 28.65 degrees at frame 10.
  const GraphCurve* rz = curveOf(curves, "arm", Channel::Rotation, 2);
  ASSERT_TRUE(rz);
  EXPECT_NEAR(rz->keys[1].value, 28.6479, 1e-3);
  EXPECT_NEAR(curveOf(curves, "arm", Channel::Rotation, 0)->keys[1].value, 0.0, 1e-3);
  // The in-between samples follow the spline: at frame 5 the Z angle is the sampled rotation's.
  const Eigen::Vector3d at5 =
      anglesFromRotation(sampleChannel(clip.tracks.at("arm").rotation, 5.0).cast<double>(), RotationOrder::XYZ);
  bool found = false;
  for (const auto& s : rz->samples)
    if (std::abs(s.x() - 5.0) < 1e-9) {
      EXPECT_NEAR(s.y(), at5.z(), 1e-3);
      found = true;
    }
  EXPECT_TRUE(found);
  // The handle slope is the curve's slope at the key (auto-clamped, uniform turn: 0.05 rad/frame).
  EXPECT_NEAR(rz->keys[1].slopeOut, 0.05 * 180.0 / M_PI, 1e-3);
  EXPECT_EQ(buildGraphCurves(clip, {"leg"}, RotationOrder::XYZ, {true, false, false}).size(), 3u);
}

TEST(GraphCurves, MovingARotationAngleKeyChangesOnlyThatAngle) {
  const Clip clip = testClip();
  const auto curves = buildGraphCurves(clip, {"arm"}, RotationOrder::ZYX);
  const GraphPoint key{{"arm", Channel::Rotation, 10.0}, 0, 0};  // the X angle
  const Clip moved = withKeysMoved(clip, curves, {key}, 2.0, 15.0, RotationOrder::ZYX);
  const auto& rotation = moved.tracks.at("arm").rotation;
  ASSERT_EQ(rotation[1].frame, 12.0);
  const Eigen::Vector3d angles =
      anglesFromRotation(rotation[1].value.cast<double>(), RotationOrder::ZYX, Eigen::Vector3d(15, 0, 28.6));
  EXPECT_NEAR(angles.x(), 15.0, 1e-3);
  EXPECT_NEAR(angles.y(), 0.0, 1e-3);
  EXPECT_NEAR(angles.z(), 28.6479, 1e-3);
}

TEST(GraphCurves, DraggingAHandleSetsTheSlopeTheCurveLeavesWith) {
  const Clip clip = testClip();
  const auto curves = buildGraphCurves(clip, {"arm"}, RotationOrder::XYZ);
  // Location X, out of the middle key: slope 3 (auto-clamped becomes aligned, both sides).
  const auto located = withHandleSlope(clip, curves, {{"arm", Channel::Translation, 10.0}, 0, +1}, 3.0, RotationOrder::XYZ);
  ASSERT_TRUE(located);
  const TranslationKey& t = located->tracks.at("arm").translation[1];
  EXPECT_EQ(t.handles, KeyHandleType::Aligned);
  EXPECT_FLOAT_EQ(t.slopeOut.x(), 3.0f);
  EXPECT_FLOAT_EQ(t.slopeIn.x(), 3.0f);
  // Rotation Y angle, into the middle key, on a free key: only that side, and the rebuilt
  // curve shows exactly the slope asked for while the other angles keep theirs.
  Clip freed = clip;
  setHandleType(freed, {{"arm", Channel::Rotation, 10.0}}, KeyHandleType::Free);
  const auto freeCurves = buildGraphCurves(freed, {"arm"}, RotationOrder::XYZ);
  const auto turned = withHandleSlope(freed, freeCurves, {{"arm", Channel::Rotation, 10.0}, 1, -1}, 2.0, RotationOrder::XYZ);
  ASSERT_TRUE(turned);
  const auto after = buildGraphCurves(*turned, {"arm"}, RotationOrder::XYZ);
  const GraphKey& ry = curveOf(after, "arm", Channel::Rotation, 1)->keys[1];
  EXPECT_NEAR(ry.slopeIn, 2.0, 1e-2);
  EXPECT_NEAR(ry.slopeOut, curveOf(freeCurves, "arm", Channel::Rotation, 1)->keys[1].slopeOut, 1e-3);
  EXPECT_NEAR(curveOf(after, "arm", Channel::Rotation, 2)->keys[1].slopeIn,
              curveOf(freeCurves, "arm", Channel::Rotation, 2)->keys[1].slopeIn, 1e-2);
  // The sampled angle just before the key follows the new slope.
  const double e = 0.01;
  const Eigen::Vector3d before =
      anglesFromRotation(sampleChannel(turned->tracks.at("arm").rotation, 10.0 - e).cast<double>(), RotationOrder::XYZ);
  EXPECT_NEAR((ry.value - before.y()) / e, 2.0, 0.05);
}

TEST(GraphCurves, ViewFramesMapsAndPicks) {
  const Clip clip = testClip();
  const auto curves = buildGraphCurves(clip, {"leg"}, RotationOrder::XYZ, {true, false, false});
  GraphEditorView view;
  view.setSize(500, 300);
  ASSERT_TRUE(view.frameCurves(curves));
  // leg's location Y runs 5 -> 15 over frames 5 -> 15: the box fills the margins exactly.
  EXPECT_NEAR(view.xForFrame(5.0), GraphEditorView::kMargin, 1e-9);
  EXPECT_NEAR(view.xForFrame(15.0), 500 - GraphEditorView::kMargin, 1e-9);
  EXPECT_NEAR(view.yForValue(15.0), GraphEditorView::kMargin, 1e-9);
  EXPECT_NEAR(view.frameForX(view.xForFrame(7.25)), 7.25, 1e-9);
  EXPECT_NEAR(view.valueForY(view.yForValue(-3.5)), -3.5, 1e-9);
  const GraphPoint key{{"leg", Channel::Translation, 15.0}, 1, 0};
  const auto pixel = view.pixelOf(curves, key);
  ASSERT_TRUE(pixel);
  EXPECT_EQ(view.pointAt(curves, {}, pixel->x() + 2, pixel->y() - 2, 6.0), key);
  EXPECT_FALSE(view.pointAt(curves, {}, pixel->x() + 40, pixel->y(), 6.0));
  // Handles are found only for the keys shown with them.
  const GraphPoint out{{"leg", Channel::Translation, 15.0}, 1, +1};
  const auto handlePixel = view.pixelOf(curves, out);
  ASSERT_TRUE(handlePixel);
  EXPECT_NE(view.pointAt(curves, {}, handlePixel->x(), handlePixel->y(), 3.0), out);
  EXPECT_EQ(view.pointAt(curves, {key}, handlePixel->x(), handlePixel->y(), 3.0), out);
  // Frame selected: only that key and its handles.
  ASSERT_TRUE(view.frameCurves(curves, {key}));
  EXPECT_GT(view.xForFrame(5.0), -1e9);
  EXPECT_LT(view.xForFrame(5.0), 0.0) << "frame 5 is outside the view framed on the key at 15";
  const double under = view.frameForX(250), perPixel = view.framesPerPixel();
  view.zoom(2.0, 250, 150);
  EXPECT_NEAR(view.frameForX(250), under, 1e-9) << "the frame under the pointer stays";
  EXPECT_NEAR(view.framesPerPixel(), perPixel / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(GraphEditorView::gridStep(0.1, 60), 10.0);
  EXPECT_DOUBLE_EQ(GraphEditorView::gridStep(0.03, 60), 2.0);
}

/// The graph editor and the dope sheet on one clip, edited through one undo stack.
class GraphEditor : public test::Timeline {
 protected:
  void SetUp() override {
    Timeline::SetUp();
    graph_.setClip(&clip());
    QObject::connect(&doc_.document, &ui::Document::clipChanged, &graph_, [this] { graph_.refresh(); });
    graph_.setClipEditor(&doc_.editor);
    graph_.setHandleFilter({"leg"});
    graph_.setChannels({true, false, false});
    graph_.resize(600, 300);
    graph_.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&graph_));
    graph_.frameAll();
    graph_.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&graph_));
  }
  QPoint pixel(const GraphPoint& point) {
    const auto at = graph_.pixelOf(point);
    EXPECT_TRUE(at);
    return at.value_or(QPoint());
  }
  ui::GraphEditorWidget graph_;
};

TEST_F(GraphEditor, DragAKeyUndoAndTheDopeSheetFollows) {
  const GraphPoint key{{"leg", Channel::Translation, 15.0}, 1, 0};  // location Y, value 15
  QTest::mouseClick(&graph_, Qt::LeftButton, Qt::NoModifier, pixel(key));
  ASSERT_EQ(graph_.selection(), std::vector<GraphPoint>{key});
  EXPECT_EQ(stack().count(), 0) << "a click selects, it does not edit";

  const QPoint from = pixel(key);
  const QPoint to(int(std::lround(graph_.view().xForFrame(18.0))), int(std::lround(graph_.view().yForValue(12.0))));
  dragOn(graph_, from, to);
  ASSERT_EQ(stack().count(), 1) << "one drag, one undo step";
  EXPECT_EQ(test::framesOf(clip(), "leg", Channel::Translation), (std::vector<double>{5.0, 18.0}));
  EXPECT_NEAR(clip().tracks.at("leg").translation[1].value.y(), 12.0, 0.1);
  EXPECT_FLOAT_EQ(clip().tracks.at("leg").translation[1].value.x(), 0.0f) << "only the dragged curve's value";
  EXPECT_TRUE(std::any_of(doc_.previews.begin(), doc_.previews.end(), [](const auto& p) { return p.has_value(); }))
      << "the drag previewed the pose";
  EXPECT_TRUE(widget_.markerPosition("leg", 18.0)) << "the dope sheet shows the moved key";
  EXPECT_FALSE(widget_.markerPosition("leg", 15.0));
  EXPECT_EQ(graph_.selection().front().key.frame, 18.0) << "the moved key stays selected";

  stack().undo();
  EXPECT_TRUE(clipsEqual(clip(), original_));
  EXPECT_TRUE(widget_.markerPosition("leg", 15.0));
  graph_.refresh();  // as the window does on the document's clipChanged
  EXPECT_TRUE(graph_.pixelOf(key)) << "the graph shows the key back at 15";
}

TEST_F(GraphEditor, DragAHandleThenSetTypesFromTheDopeSheetsClip) {
  const GraphPoint key{{"leg", Channel::Translation, 5.0}, 1, 0};
  QTest::mouseClick(&graph_, Qt::LeftButton, Qt::NoModifier, pixel(key));
  const GraphPoint handle{key.key, 1, +1};
  const QPoint from = pixel(handle);
  // Up to slope 2: the handle's frame (a third of the way) and value key + 2 * span.
  const double span = (15.0 - 5.0) / 3.0;
  const QPoint to(from.x(), int(std::lround(graph_.view().yForValue(5.0 + 2.0 * span))));
  dragOn(graph_, from, to);
  ASSERT_EQ(stack().count(), 1);
  const TranslationKey& k = clip().tracks.at("leg").translation[0];
  EXPECT_EQ(k.handles, KeyHandleType::Aligned);
  EXPECT_NEAR(k.slopeOut.y(), 2.0, 0.05);

  graph_.setSelectedHandleType(KeyHandleType::Vector);
  ASSERT_EQ(stack().count(), 2);
  EXPECT_EQ(clip().tracks.at("leg").translation[0].handles, KeyHandleType::Vector);
  graph_.setSelectedInterpolation(Interpolation::Linear);
  EXPECT_EQ(clip().tracks.at("leg").translation[0].interpolation, Interpolation::Linear);
  // The dope sheet's interpolation edit and the graph's are the same keys.
  stack().undo();
  stack().undo();
  stack().undo();
  EXPECT_TRUE(clipsEqual(clip(), original_));
}

TEST_F(GraphEditor, KeysFrameTheView) {
  const GraphPoint key{{"leg", Channel::Translation, 15.0}, 1, 0};
  QTest::mouseClick(&graph_, Qt::LeftButton, Qt::NoModifier, pixel(key));
  QTest::keyClick(&graph_, Qt::Key_F);
  EXPECT_LT(graph_.view().xForFrame(5.0), 0.0) << "F frames the selected key";
  QTest::keyClick(&graph_, Qt::Key_Home);
  EXPECT_NEAR(graph_.view().xForFrame(5.0), GraphEditorView::kMargin, 1.0) << "Home frames every curve";
  const double before = graph_.view().framesPerPixel();
  QWheelEvent wheel(QPointF(300, 150), graph_.mapToGlobal(QPointF(300, 150)), QPoint(), QPoint(0, 120), Qt::NoButton,
                    Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&graph_, &wheel);
  EXPECT_LT(graph_.view().framesPerPixel(), before) << "the wheel zooms in";
}

class GraphEditorWindow : public test::WindowFixture {};

TEST_F(GraphEditorWindow, OpenDragUndoWithCtrlZAndTheDopeSheetAgrees) {
  openExample();
  ASSERT_TRUE(waitForWeights());
  click(handlePixel(handle("head")));
  ASSERT_EQ(document().selection(), std::vector<int>{handle("head")});
  QAction* open = window_.findChild<QAction*>("graphEditorAction");
  ASSERT_TRUE(open);
  open->trigger();
  GraphEditorDock* dock = window_.animation().graphEditorDock();
  ASSERT_TRUE(dock->isVisible());
  GraphEditorWidget* graph = dock->graph();
  QApplication::processEvents();
  EXPECT_EQ(graph->handleFilter(), QStringList{"head"});
  ASSERT_EQ(graph->curves().size(), 3u) << "the head has rotation keys only: three angle curves";
  graph->frameAll();

  const Clip before = document().clip();
  const int steps = document().undoStack()->count();
  // A key of the curve whose value changes most, so its key stands apart from the others.
  const GraphCurve* curve = &graph->curves()[0];
  for (const GraphCurve& c : graph->curves())
    if (std::abs(c.keys[1].value - c.keys[0].value) > std::abs(curve->keys[1].value - curve->keys[0].value)) curve = &c;
  const GraphPoint key{curve->keys[1].id, curve->component, 0};
  const double frame = key.key.frame;
  const auto from = graph->pixelOf(key);
  ASSERT_TRUE(from);
  QTest::mouseClick(graph, Qt::LeftButton, Qt::NoModifier, *from);
  ASSERT_EQ(graph->selection().size(), 1u);
  const GraphPoint picked = graph->selection().front();
  const std::vector<GraphCurve> startCurves = graph->curves();
  const QPoint to(int(std::lround(graph->view().xForFrame(frame + 4.0))), from->y() - 30);
  dragOn(*graph, *from, to);
  EXPECT_EQ(document().undoStack()->count(), steps + 1) << "the drag is one undo step";
  EXPECT_TRUE(hasKey(document().clip(), {"head", Channel::Rotation, frame + 4.0}));
  EXPECT_FALSE(hasKey(document().clip(), {"head", Channel::Rotation, frame}));
  const GraphPoint moved{{"head", Channel::Rotation, frame + 4.0}, picked.component, 0};
  const auto where = findGraphKey(graph->curves(), moved);
  ASSERT_TRUE(where) << "the graph shows the key where it was dropped";
  const auto was = findGraphKey(startCurves, picked);
  ASSERT_TRUE(was);
  EXPECT_GT(graph->curves()[where->first].keys[where->second].value, startCurves[was->first].keys[was->second].value + 0.5)
      << "dragged up: the angle grew";
  TimelineWidget* sheet = window_.animation().timelineDock()->timeline();
  EXPECT_TRUE(sheet->markerPosition("head", frame + 4.0)) << "the dope sheet shows the key where it was dragged";

  // Ctrl+Z to whatever has the focus (the graph editor, after the click): the window's Undo.
  QWidget* focused = QApplication::focusWidget();
  ASSERT_TRUE(focused);
  QTest::keyClick(focused, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_TRUE(clipsEqual(document().clip(), before)) << "Ctrl+Z undoes the drag";
  EXPECT_TRUE(sheet->markerPosition("head", frame));
  EXPECT_FALSE(sheet->markerPosition("head", frame + 4.0));
  EXPECT_TRUE(graph->pixelOf(key)) << "the graph shows the key back";

  // The picture for the README: the graph editor on the example's head.
  dock->resize(900, 320);
  QApplication::processEvents();
  const QImage shot = dock->grab().toImage();
  ASSERT_FALSE(shot.isNull());
  int coloured = 0;
  for (int y = 0; y < shot.height(); y += 2)
    for (int x = 0; x < shot.width(); x += 2) {
      const QColor c = shot.pixelColor(x, y);
      if (c.red() > 180 && c.green() < 120 && c.blue() < 120) ++coloured;  // the red X curve
    }
  EXPECT_GT(coloured, 10) << "the curves are drawn";
  if (const char* out = std::getenv("POSEMLS_GRAPH_EDITOR_SCREENSHOT")) {
    EXPECT_TRUE(shot.save(QString::fromLocal8Bit(out)));
  }
}

}  // namespace
}  // namespace posemls::ui
