// What the view shows of a posed surface (issue 34 items 6 and 7), each as a person does
// it: a dock used first, then the mouse and keys in the view. The display proxy of a drag
// faces the way the surface does (quadric decimation alone folded thin parts over: dark
// specks); pieces lying on the body (clothing, a mesh split along a seam) move with it
// under topological weights too, and the seam stays closed and shades as one surface.

#include <gtest/gtest.h>

#include <QComboBox>
#include <QMenu>
#include <algorithm>

#include "document/display_proxy.h"
#include "document/display_state.h"
#include "hard_meshes.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/project/project.h"
#include "posing_fixture.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

std::filesystem::path armadilloExample() {
  return test::sourceDir() / "examples" / "02_armadillo_pose" / "armadillo_pose.posemls";
}

class PosedSurfaces : public test::WindowFixture {};

// Item 6: the 43k armadillo with a 10,000-vertex proxy (View > Display Proxy), its thigh
// dragged by the rotate gizmo's ring. Before, 112 of the proxy's vertex normals pointed
// into the body (1,525 of its triangles faced away): dark specks all over the drag.
TEST_F(PosedSurfaces, TheProxyOfADragFacesTheWayTheSurfaceDoes) {
  if (!std::filesystem::exists(test::sharedMesh("armadillo.obj"))) GTEST_SKIP() << "needs the shared armadillo";
  ASSERT_TRUE(window_.openFile(toQString(armadilloExample())));
  auto* choice = window_.findChild<QMenu*>("displayProxyMenu");
  ASSERT_NE(choice, nullptr);
  QAction* tenThousand = nullptr;
  for (QAction* a : choice->actions())
    if (a->data().toInt() == 10000) tenThousand = a;
  ASSERT_NE(tenThousand, nullptr);
  tenThousand->trigger();
  ASSERT_TRUE(waitForWeights(120000));
  ASSERT_TRUE(QTest::qWaitFor([&] { return document().display().displayProxy().ready(); }, 120000)) << "no proxy built";

  useADockThenTheView();
  const int thigh = handle("thigh.L");
  click(handlePixel(thigh));
  ASSERT_EQ(document().activeHandle(), thigh) << "the click picks the thigh";
  window_.findChild<QAction*>("rotateGizmoAction")->trigger();
  const QPoint end = beginViewRingDrag(0.6f, 6);
  ASSERT_TRUE(document().display().showingProxy()) << "the drag shows the proxy";

  const DisplayProxy& proxy = document().display().displayProxy();
  const std::vector<Eigen::Vector3f> full =
      deformMesh(document().restMesh(), document().rig(), document().pose(), document().options());
  std::vector<Eigen::Vector3f> fullNormals;
  computeVertexNormals(full, document().restMesh().triangles, fullNormals);
  ASSERT_EQ(proxy.normals().size(), proxy.mesh().sourceVertex.size());
  std::size_t reversed = 0, facingAway = 0;
  for (std::size_t i = 0; i < proxy.normals().size(); ++i)
    if (proxy.normals()[i].dot(fullNormals[proxy.mesh().sourceVertex[i]]) < 0.0f) ++reversed;
  for (const Triangle& t : proxy.mesh().mesh.triangles) {
    const auto& p = proxy.positions();
    const Eigen::Vector3f face = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    Eigen::Vector3f surface = Eigen::Vector3f::Zero();
    for (std::uint32_t v : t) surface += fullNormals[proxy.mesh().sourceVertex[v]];
    if (face.dot(surface) < 0.0f) ++facingAway;
  }
  EXPECT_LE(reversed, proxy.normals().size() / 2000) << "vertex normals reversed (dark specks)";
  EXPECT_LT(facingAway, proxy.mesh().mesh.triangles.size() / 500) << "triangles folded over";
  EXPECT_FALSE(viewport().grabFramebuffer().isNull());
  QTest::mouseRelease(&viewport(), Qt::LeftButton, Qt::NoModifier, end);
  EXPECT_FALSE(document().display().showingProxy());
}

// Item 7: the armadillo split at the hip (its cut's vertices doubled) with a flap lying
// on the skin there as a piece of its own; the user picks Topological in the Properties
// dock, picks the thigh in the view and types R 4 5 Enter. The cut stays closed and the
// flap stays on the skin (before: the flap rose to 5x its gap, the cut opened 4% of the height).
TEST_F(PosedSurfaces, PiecesOnTheBodyMoveWithItUnderTopologicalWeights) {
  if (!std::filesystem::exists(test::sharedMesh("armadillo.obj"))) GTEST_SKIP() << "needs the shared armadillo";
  const Project example = loadProject(armadilloExample());
  const Mesh whole = loadProjectMesh(example, armadilloExample());
  const float diagonal = boundingBox(whole.positions).diagonal();
  const RigHandle& thighHandle = example.rig.handles[std::size_t(example.rig.find("thigh.L"))];
  const Eigen::Vector3f across = Eigen::Vector3f(0.2f, 1.0f, 0.1f).normalized();
  const Mesh split = test::splitByPlane(whole, across, across.dot(thighHandle.head));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> flap;
  const float lift = 0.006f * diagonal;
  const Mesh mesh = test::withFlap(split, thighHandle.head, 2.5f * thighHandle.radius, lift, flap);
  ASSERT_GT(flap.size(), 1000u);
  const auto dir = test::scratchDir("gui_posed_surfaces");
  saveMesh(mesh, dir / "armadillo_pieces.obj");
  Project project = newProject(dir / "armadillo_pieces.obj", example.rig, dir / "pieces.posemls", UpAxis::PosY, false);
  project.deformation = example.deformation;
  saveProject(project, dir / "pieces.posemls");
  ASSERT_TRUE(window_.openFile(toQString(dir / "pieces.posemls")));
  ASSERT_TRUE(waitForWeights(120000));

  // The Properties dock: its Distance box by the keyboard, as a person tabbing to it.
  auto* distance = window_.findChild<QComboBox*>("distanceCombo");
  ASSERT_NE(distance, nullptr);
  ASSERT_EQ(distance->currentIndex(), 0);
  distance->setFocus();
  QTest::keyClick(distance, Qt::Key_Down);
  ASSERT_EQ(document().options().weights.distance, DistanceType::Topological);
  ASSERT_TRUE(waitForWeights(120000));

  QTest::mouseClick(&viewport(), Qt::MiddleButton, Qt::NoModifier, QPoint(5, 5));
  viewport().setFocus();
  const int thigh = handle("thigh.L");
  click(handlePixel(thigh));
  ASSERT_EQ(document().activeHandle(), thigh) << "the click picks the thigh";
  for (Qt::Key k : {Qt::Key_R, Qt::Key_4, Qt::Key_5, Qt::Key_Return}) keyToFocused(k);
  ASSERT_GT(maxMove(document().display().positions(), mesh.positions), 0.05f * diagonal) << "R 45 Enter turned the thigh";

  const std::vector<Eigen::Vector3f>& posed = document().display().positions();
  ASSERT_EQ(posed.size(), mesh.vertexCount());
  const std::vector<Eigen::Vector3f>& normals = document().display().normals();
  float widestCut = 0.0f, seamShading = 0.0f;
  std::size_t onTheCut = 0;
  for (std::size_t v = whole.vertexCount(); v < split.vertexCount(); ++v) {
    const auto twin = std::size_t(std::find(whole.positions.begin(), whole.positions.end(), split.positions[v]) - whole.positions.begin());
    ASSERT_LT(twin, whole.vertexCount());
    widestCut = std::max(widestCut, (posed[v] - posed[twin]).norm());
    const bool twinUsed = std::any_of(split.triangles.begin(), split.triangles.end(),
                                      [&](const Triangle& t) { return t[0] == twin || t[1] == twin || t[2] == twin; });
    if (twinUsed && onTheCut++ < 200) seamShading = std::max(seamShading, (normals[v] - normals[twin]).norm());
  }
  EXPECT_LT(widestCut, 1e-4f * diagonal) << "the cut opened";
  ASSERT_GT(onTheCut, 20u);
  EXPECT_LT(seamShading, 1e-3f) << "the two sides of the cut shade apart: a dark line";
  std::vector<float> gaps;
  for (const auto& [body, copy] : flap) gaps.push_back((posed[copy] - posed[body]).norm() / lift);
  std::sort(gaps.begin(), gaps.end());
  EXPECT_LT(gaps[gaps.size() * 95 / 100], 1.25f) << "the flap left the skin";
  EXPECT_LT(gaps.back(), 1.5f);
}

}  // namespace
}  // namespace posemls::ui
