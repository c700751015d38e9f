// The character's own frame in the window (issue 32): View > Up Axis > Auto reads the up
// from the structure and every up-axis change is one undo step (Ctrl+Z pressed to the
// focused window after using a dock); Front and Side look at the character's face and
// its side whatever axis it faces in the file; after an up-axis override G then Z moves
// along the character's up; Rig > Place Markers takes clicks on the mesh and fits with
// them, the joint going where the user clicked.

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QStatusBar>
#include <cmath>
#include <numbers>

#include "actions/rig_actions.h"
#include "gui_test_support.h"
#include "hard_meshes.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "posing_fixture.h"
#include "test_paths.h"
#include "tools/marker_tool.h"

namespace posemls::ui {
namespace {

class CharacterFrame : public test::WindowFixture {
 protected:
  /// The shared human written as `name`, each point through `turn`.
  QString humanFile(const char* name, const Eigen::Matrix3f& turn) {
    const auto path = test::scratchDir("gui_character_frame") / name;
    Mesh human = loadMesh(test::sharedMesh("human_man.obj"));
    for (Eigen::Vector3f& p : human.positions) p = turn * p;
    saveMesh(human, path);
    return QString::fromStdString(path.string());
  }
  static Eigen::Matrix3f turnUpTo(const Eigen::Vector3f& up) {
    return Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitY(), up).toRotationMatrix();
  }
  static float height(const Mesh& mesh) {
    const BoundingBox box = boundingBox(mesh.positions);
    return box.max.y() - box.min.y();
  }
};

TEST_F(CharacterFrame, UpAxisAutoReadsTheStructureAndEveryChangeUndoes) {
  ASSERT_TRUE(window_.openFile(humanFile("human_zup.obj", turnUpTo(Eigen::Vector3f::UnitZ()))));
  ASSERT_EQ(document().meshFrame().upAxis, UpAxis::PosZ);
  const float standing = height(document().restMesh());

  window_.findChild<QAction*>("upAxis+y")->trigger();  // overridden: the file's frame, lying down
  EXPECT_EQ(document().meshFrame().upAxis, UpAxis::PosY);
  EXPECT_LT(height(document().restMesh()), 0.5f * standing);
  QAction* autoUp = window_.findChild<QAction*>("upAxisAuto");
  ASSERT_NE(autoUp, nullptr);
  autoUp->trigger();
  EXPECT_EQ(document().meshFrame().upAxis, UpAxis::PosZ) << "read from the feet, not the flat side";
  EXPECT_NEAR(height(document().restMesh()), standing, 1e-3f * standing);
  EXPECT_TRUE(window_.findChild<QAction*>("upAxis+z")->isChecked());

  // Ctrl+Z to the focused window after a dock: back to +Y, lying; again: still +Y (the
  // override and Auto are one step each); Redo puts the override back.
  useADockThenTheView();
  keyToFocused(Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(document().meshFrame().upAxis, UpAxis::PosY);
  EXPECT_LT(height(document().restMesh()), 0.5f * standing);
  EXPECT_TRUE(window_.findChild<QAction*>("upAxis+y")->isChecked());
  keyToFocused(Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(document().meshFrame().upAxis, UpAxis::PosZ) << "the file opened +Z: undoing the override";
  QTest::keySequence(QApplication::focusWidget(), QKeySequence::Redo);
  EXPECT_EQ(document().meshFrame().upAxis, UpAxis::PosY) << "redone: the override";
}

TEST_F(CharacterFrame, FrontAndSideViewsFaceTheCharacterNotTheFileAxes) {
  // The human turned to face +X in the file: Front puts the eye on +X, Side on its left (-Z).
  const Eigen::Matrix3f faceX = Eigen::AngleAxisf(float(std::numbers::pi) / 2.0f, Eigen::Vector3f::UnitY()).toRotationMatrix();
  ASSERT_TRUE(window_.openFile(humanFile("human_facing_x.obj", faceX)));
  EXPECT_GT(document().characterForward().x(), 0.95f);
  useADockThenTheView();
  keyToFocused(Qt::Key_1, Qt::ControlModifier);
  const Eigen::Vector3f eye = viewport().camera().eye() - viewport().camera().target();
  EXPECT_GT(eye.normalized().x(), 0.99f) << "Front looks at the face";
  keyToFocused(Qt::Key_2, Qt::ControlModifier);
  const Eigen::Vector3f side = (viewport().camera().eye() - viewport().camera().target()).normalized();
  EXPECT_LT(side.z(), -0.99f) << "Side looks at the character's left (its left is -Z when it faces +X)";
}

TEST_F(CharacterFrame, AfterAnUpAxisOverrideGThenZMovesAlongTheCharactersUp) {
  ASSERT_TRUE(window_.openFile(humanFile("human_zup_g.obj", turnUpTo(Eigen::Vector3f::UnitZ()))));
  ASSERT_EQ(document().meshFrame().upAxis, UpAxis::PosZ);
  ASSERT_TRUE(window_.rigActions().loadTemplate(QStringLiteral(POSEMLS_RIGS_DIR) + "/biped.json"));
  ASSERT_TRUE(waitForWeights());
  const int hips = handle("hips");
  document().setSelection({hips});
  viewport().showView(ViewPreset::Front);
  QApplication::processEvents();
  useADockThenTheView();
  const QPoint at = handlePixel(hips);
  // On xcb a cursor move arrives later: wait until the view has seen it before G.
  QTest::mouseMove(&viewport(), at);
  QTest::qWait(50);
  key(Qt::Key_G);
  key(Qt::Key_Z);
  QTest::mouseMove(&viewport(), at - QPoint(0, 60));  // up the screen
  QTest::qWait(50);
  key(Qt::Key_Return);
  const Eigen::Vector3f moved = document().globals()[std::size_t(hips)].translation();
  EXPECT_GT(moved.y(), 0.01f) << "Z is the file's Z: the character's up (+Y in the view)";
  EXPECT_LT(std::abs(moved.x()) + std::abs(moved.z()), 1e-4f) << "and only along it";
}

TEST_F(CharacterFrame, PlaceMarkersTakesClicksOnTheMeshAndFitsWithThem) {
  ASSERT_TRUE(window_.openFile(humanFile("human_markers.obj", Eigen::Matrix3f::Identity())));
  const QString biped = QStringLiteral(POSEMLS_RIGS_DIR) + "/biped.json";
  ASSERT_TRUE(window_.rigActions().loadTemplate(biped));
  const Rig before = document().rig();
  const RigHandle& forearm = before.handles[std::size_t(before.find("forearm.L"))];
  const Eigen::Vector3f wrist = forearm.head + 0.6f * (forearm.tail - forearm.head);  // a little short of the fit's
  viewport().showView(ViewPreset::Front);
  QApplication::processEvents();

  useADockThenTheView();
  window_.rigActions().placeMarkersAction()->trigger();
  ASSERT_TRUE(viewport().markerTool().active());
  EXPECT_TRUE(window_.statusBar()->currentMessage().contains("chin")) << window_.statusBar()->currentMessage().toStdString();
  keyToFocused(Qt::Key_Space);  // skip the chin
  EXPECT_TRUE(window_.statusBar()->currentMessage().contains("wrist.L")) << window_.statusBar()->currentMessage().toStdString();
  click(viewport().pixelOf(wrist).toPoint());
  ASSERT_EQ(viewport().markerTool().placed().points.count("wrist.L"), 1u);
  const Eigen::Vector3f placed = viewport().markerTool().placed().points.at("wrist.L");
  EXPECT_LT((placed - wrist).norm(), 0.05f) << "in the middle of the forearm under the cursor, not on its skin";
  keyToFocused(Qt::Key_Return);
  EXPECT_FALSE(viewport().markerTool().active());
  const Rig& after = document().rig();
  EXPECT_LT((after.handles[std::size_t(after.find("hand.L"))].head - placed).norm(), 0.03f) << "the wrist where it was clicked";
  EXPECT_TRUE(window_.statusBar()->currentMessage().contains("with 1 markers")) << window_.statusBar()->currentMessage().toStdString();
  // One undo step back to the fit without markers.
  keyToFocused(Qt::Key_Z, Qt::ControlModifier);
  EXPECT_LT((document().rig().handles[std::size_t(before.find("hand.L"))].head - before.handles[std::size_t(before.find("hand.L"))].head).norm(),
            1e-5f);

  // Esc gives up without fitting.
  const Rig kept = document().rig();
  window_.rigActions().placeMarkersAction()->trigger();
  ASSERT_TRUE(viewport().markerTool().active());
  keyToFocused(Qt::Key_Escape);
  EXPECT_FALSE(viewport().markerTool().active());
  EXPECT_EQ(document().rig().handles.size(), kept.handles.size());
}

}  // namespace
}  // namespace posemls::ui
