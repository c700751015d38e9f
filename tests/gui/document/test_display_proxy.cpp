// The display proxy: while a gizmo drags (real mouse events) or playback plays, the view
// deforms and draws the decimated subset of the rest vertices; everything read outside
// the view, a pose exported mid-drag included, is the full mesh, equal to what the CLI
// samples from the saved project at the same frame.

#include <gtest/gtest.h>

#include <QApplication>
#include <QTest>
#include <QUndoStack>
#include <cmath>

#include "cli_runner.h"
#include "document/display_proxy.h"
#include "document/display_state.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/mesh/mesh_io.h"
#include "posing_fixture.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

class DisplayProxyTest : public test::WindowFixture {
 protected:
  void SetUp() override {
    WindowFixture::SetUp();
    openExample();
    document().display().setProxySetting(4000);  // the figure is below the automatic threshold
    ASSERT_TRUE(waitForWeights());
    ASSERT_TRUE(QTest::qWaitFor([&] { return document().display().displayProxy().ready(); }, 60000)) << "no proxy built";
  }
  /// The full deformation of the document's pose, computed here from scratch.
  std::vector<Eigen::Vector3f> fullShape() {
    return deformMesh(document().restMesh(), document().rig(), document().pose(), document().options());
  }
  float diagonal() { return boundingBox(document().restMesh().positions).diagonal(); }
};

TEST_F(DisplayProxyTest, AGizmoDragDrawsTheProxyAndExportsTheFullMesh) {
  const DisplayProxy& proxy = document().display().displayProxy();
  const std::size_t full = document().restMesh().vertexCount();
  EXPECT_LE(proxy.mesh().mesh.vertexCount(), 4000u);
  EXPECT_FALSE(document().display().showingProxy());

  const int upper = handle("upper_arm.R");
  click(handlePixel(upper));
  window_.findChild<QAction*>("rotateGizmoAction")->trigger();
  const QPoint from = gizmoPoint(GizmoPart::RingView);
  const QPoint centre = viewport().pixelOf(viewport().poseTool().gizmoFrame()->pivot).toPoint();
  const QPoint offset = from - centre;
  const float r = std::hypot(float(offset.x()), float(offset.y())), a0 = std::atan2(float(offset.y()), float(offset.x()));
  const auto at = [&](float a) { return centre + QPoint(int(std::lround(r * std::cos(a))), int(std::lround(r * std::sin(a)))); };
  // Pictures of the mesh alone: no handles, no selection (so no gizmo), both put back.
  const auto picture = [&] {
    const std::vector<int> selection = document().selection();
    document().setSelection({});
    viewport().setHandlesVisible(false);
    const QImage image = viewport().grabFramebuffer();
    viewport().setHandlesVisible(true);
    document().setSelection(selection);
    return image;
  };
  const QImage before = picture();
  const int beforeDrag = document().undoStack()->index();
  const std::vector<Eigen::Vector3f> shapeBefore = document().display().positions();
  QTest::mouseMove(&viewport(), from);
  QTest::mousePress(&viewport(), Qt::LeftButton, Qt::NoModifier, from);
  for (int i = 1; i <= 5; ++i) QTest::mouseMove(&viewport(), at(a0 - 0.1f * float(i)));
  ASSERT_TRUE(document().display().showingProxy()) << "the drag shows the proxy";
  EXPECT_EQ(document().display().lastUpdateTimings().vertices, proxy.mesh().mesh.vertexCount());
  const QImage duringDrag = viewport().grabFramebuffer();
  EXPECT_FALSE(duringDrag.isNull());

  // The proxy's points lie on the full result.
  const auto shape = fullShape();
  for (std::size_t i = 0; i < proxy.mesh().sourceVertex.size(); i += 37)
    ASSERT_LT((proxy.positions()[i] - shape[proxy.mesh().sourceVertex[i]]).norm(), 1e-5f * diagonal());

  // Mid-drag, an exported pose is the full mesh of the pose shown.
  const auto dir = test::scratchDir("gui_display_proxy");
  ASSERT_TRUE(window_.exports().exportPoseAsMesh(toQString(dir / "during.obj")));
  const Mesh during = loadMesh(dir / "during.obj");
  ASSERT_EQ(during.vertexCount(), full);
  EXPECT_LT(maxMove(during.positions, shape), 1e-4f * diagonal());
  EXPECT_TRUE(document().display().showingProxy()) << "exporting does not end the drag";

  for (int i = 6; i <= 10; ++i) QTest::mouseMove(&viewport(), at(a0 - 0.1f * float(i)));
  QTest::mouseRelease(&viewport(), Qt::LeftButton, Qt::NoModifier, at(a0 - 1.0f));
  EXPECT_FALSE(document().display().showingProxy()) << "the drag ended: the full mesh again";
  EXPECT_EQ(document().display().lastUpdateTimings().vertices, full);
  EXPECT_LT(maxMove(document().display().positions(), fullShape()), 1e-6f * diagonal());

  // The full mesh stayed on the GPU through the drag (its own buffers beside the
  // proxy's) and is streamed the new pose: the picture shows the posed arm, not the
  // pose it held when the drag began nor the proxy; undone, the first picture again.
  const QImage afterDrag = picture();
  EXPECT_NE(afterDrag, before) << "the full mesh's buffers kept the pose from before the drag";
  EXPECT_NE(afterDrag, duringDrag);
  const int afterDragIndex = document().undoStack()->index();
  document().undoStack()->setIndex(beforeDrag);
  EXPECT_LT(maxMove(document().display().positions(), shapeBefore), 1e-6f * diagonal()) << "undone: the pose from before";
  EXPECT_EQ(picture(), before) << "the first pose streamed back into the full mesh's buffers";
  document().undoStack()->setIndex(afterDragIndex);
  EXPECT_EQ(picture(), afterDrag);

  // After the drag (auto key at the current frame): the export equals the CLI's sample
  // of the saved project at that frame.
  window_.document().saveAs(toQString(dir / "shot.posemls"));
  ASSERT_TRUE(window_.exports().exportPoseAsMesh(toQString(dir / "after.obj")));
  const auto cli = test::runCli("sample '" + (dir / "shot.posemls").string() + "' --frame " +
                                std::to_string(document().currentFrame()) + " -o '" + (dir / "cli.obj").string() + "'");
  ASSERT_EQ(cli.exitCode, 0) << cli.output;
  const Mesh after = loadMesh(dir / "after.obj"), sampled = loadMesh(dir / "cli.obj");
  ASSERT_EQ(after.vertexCount(), sampled.vertexCount());
  EXPECT_LT(maxMove(after.positions, sampled.positions), 1e-4f * diagonal());
  EXPECT_GT(maxMove(after.positions, document().restMesh().positions), 0.02f * diagonal()) << "the pose moved the arm";
}

TEST_F(DisplayProxyTest, PlaybackShowsTheProxyUntilItStopsAndTheSettingTurnsItOff) {
  document().display().beginInteraction();  // what playback's start does
  document().setCurrentFrame(10.0);
  EXPECT_TRUE(document().display().showingProxy());
  EXPECT_LT(maxMove(document().display().positions(), fullShape()), 1e-6f * diagonal())
      << "the full positions are deformed on first use";
  document().display().endInteraction();
  EXPECT_FALSE(document().display().showingProxy());

  document().display().setProxySetting(0);
  EXPECT_FALSE(document().display().displayProxy().ready());
  document().display().beginInteraction();
  document().setCurrentFrame(12.0);
  EXPECT_FALSE(document().display().showingProxy()) << "the proxy is off";
  document().display().endInteraction();

  EXPECT_EQ(DisplayProxy::targetFor(-1, 100000), 0u) << "automatic: none below the threshold";
  EXPECT_EQ(DisplayProxy::targetFor(-1, 700000), std::size_t(DisplayProxy::kAutoTargetVertices));
  EXPECT_EQ(DisplayProxy::targetFor(-1, 58000), 0u) << "a GPU draws 58k at the clip's rate";
  DisplayProxy::setSoftwareRenderer(true);  // a software renderer draws a smaller one, from a smaller mesh on
  EXPECT_EQ(DisplayProxy::targetFor(-1, 700000), std::size_t(DisplayProxy::kAutoTargetSoftwareVertices));
  EXPECT_EQ(DisplayProxy::targetFor(-1, 43000), std::size_t(DisplayProxy::kAutoTargetSoftwareVertices));
  EXPECT_EQ(DisplayProxy::targetFor(-1, 20000), 0u);
  DisplayProxy::setSoftwareRenderer(false);
  EXPECT_EQ(DisplayProxy::targetFor(50000, 80000), 0u) << "not worth it for a mesh hardly larger";
  EXPECT_EQ(DisplayProxy::targetFor(50000, 300000), 50000u);
}

}  // namespace
}  // namespace posemls::ui
