// A rigged glTF opened in the window (issue 35), as a person does it: File > Open on the
// shared CesiumMan asks whether to use its skeleton; yes gives its 19 bones as the rig
// and its walk as the clip, which the arrow keys step through after a dock had the focus;
// no opens the bare mesh.

#include <gtest/gtest.h>

#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QPushButton>
#include <QUndoStack>

#include "actions/motion_actions.h"
#include "dialogs/motion_mapping_dialog.h"
#include "document/display_state.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "posemls/project/project_save.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "timeline/timeline_dock.h"
#include "timeline/animation_controller.h"
#include "posing_fixture.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

class RiggedImport : public test::WindowFixture {
 protected:
  QString cesiumMan() { return toQString(test::sharedMesh("../anim/CesiumMan.gltf")); }
};

TEST_F(RiggedImport, OpeningARiggedGltfOffersItsSkeletonAndWalk) {
  if (!QFileInfo::exists(cesiumMan())) GTEST_SKIP() << "needs the shared CesiumMan";
  QString asked;
  window_.setSkinQuestion([&](const QString& text) {
    asked = text;
    return true;
  });
  ASSERT_TRUE(window_.openFile(cesiumMan()));
  EXPECT_TRUE(asked.startsWith("CesiumMan.gltf is rigged")) << asked.toStdString();
  ASSERT_EQ(document().rig().handles.size(), 19u);
  ASSERT_EQ(document().project()->clips.size(), 1u);
  EXPECT_EQ(document().project()->clip().name, "animation_0");
  EXPECT_EQ(document().project()->clip().endFrame, 60.0);
  ASSERT_TRUE(waitForWeights());

  useADockThenTheView();
  const double start = document().currentFrame();
  const std::vector<Eigen::Vector3f> before = document().display().positions();
  for (int i = 0; i < 10; ++i) keyToFocused(Qt::Key_Right);
  EXPECT_EQ(document().currentFrame(), start + 10.0) << "Right steps the walk a frame at a time";
  EXPECT_GT(maxMove(document().display().positions(), before), 0.05f) << "the walk moved the legs";
  EXPECT_EQ(document().display().positions().size(), 3273u) << "the file's own vertices";
}

TEST_F(RiggedImport, DecliningTheSkeletonOpensTheBareMesh) {
  if (!QFileInfo::exists(cesiumMan())) GTEST_SKIP() << "needs the shared CesiumMan";
  window_.setSkinQuestion([](const QString&) { return false; });
  ASSERT_TRUE(window_.openFile(cesiumMan()));
  EXPECT_TRUE(document().rig().handles.empty());
  EXPECT_EQ(document().restMesh().vertexCount(), 3273u);
  ASSERT_EQ(document().project()->clips.size(), 1u);
  EXPECT_TRUE(document().project()->clip().tracks.empty()) << "an empty clip, as for any mesh";
}

// File > Import Motion on a project of the shared human with the human template: the
// mapping dialog proposes CMU's joints, the person changes one bone's by the keyboard and
// presses OK; the clip is added and shown, listed in the timeline's clip box, one undo step.
TEST_F(RiggedImport, ImportingAMotionCaptureAddsAClipThroughTheMappingDialog) {
  const auto walk = test::sharedMesh("../anim/cmu_12_01_walk.bvh"), man = test::sharedMesh("human_man.obj");
  if (!std::filesystem::exists(walk) || !std::filesystem::exists(man)) GTEST_SKIP() << "needs the shared human and CMU walk";
  const auto dir = test::scratchDir("gui_import_motion");
  const Rig rig = fitRig(loadRig(test::sourceDir() / "rigs" / "human.json"), loadMesh(man)).rig;
  saveProject(newProject(man, rig, dir / "man.posemls"), dir / "man.posemls");
  ASSERT_TRUE(window_.openFile(toQString(dir / "man.posemls")));
  ASSERT_TRUE(waitForWeights());
  useADockThenTheView();
  const int steps = document().undoStack()->index();

  window_.motions().setPathChooser([&] { return toQString(walk); });
  bool shown = false;
  window_.motions().setDialogRunner([&](QDialog& dialog) {
    shown = true;
    auto& mapping = dynamic_cast<MotionMappingDialog&>(dialog);
    QComboBox* spine = mapping.jointBox("spine");
    EXPECT_EQ(spine->currentText().toStdString(), "Spine") << "proposed from the CMU names";
    EXPECT_EQ(mapping.jointBox("thigh.L")->currentText().toStdString(), "LeftUpLeg");
    dialog.show();
    spine->setFocus();
    QTest::keyClick(spine, Qt::Key_Up);  // the joint before Spine in the file: LowerBack
    EXPECT_EQ(spine->currentText().toStdString(), "LowerBack");
    QPushButton* ok = dialog.findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok);
    QTest::mouseClick(ok, Qt::LeftButton);
    return dialog.result();
  });
  window_.motions().importMotionAction()->trigger();
  ASSERT_TRUE(shown);
  ASSERT_EQ(document().project()->clips.size(), 2u);
  EXPECT_EQ(document().project()->activeClip, 1);
  EXPECT_EQ(document().clip().name, "cmu_12_01_walk");
  EXPECT_NEAR(document().clip().fps, 120.0, 0.01);
  EXPECT_TRUE(document().clip().tracks.count("spine"));
  QComboBox* clips = window_.animation().timelineDock()->clipBox();
  ASSERT_EQ(clips->count(), 2);
  EXPECT_EQ(clips->currentText().toStdString(), "cmu_12_01_walk");
  // The dialog had the window's activation: back to the window, as a person's click does.
  window_.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window_));

  // The timeline's clip box by the keyboard: back to the first clip, then forward again.
  clips->setFocus();
  ASSERT_TRUE(clips->hasFocus());
  QTest::keyClick(clips, Qt::Key_Up);
  EXPECT_EQ(document().project()->activeClip, 0);
  QTest::keyClick(clips, Qt::Key_Down);
  EXPECT_EQ(document().project()->activeClip, 1);
  // Undo, as a person does in the view: the clip choices, then the import.
  useADockThenTheView();
  for (int i = 0; i < 3; ++i) keyToFocused(Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(document().undoStack()->index(), steps);
  EXPECT_EQ(document().project()->clips.size(), 1u);
  EXPECT_EQ(document().project()->activeClip, 0);
  EXPECT_EQ(clips->count(), 1);
}

}  // namespace
}  // namespace posemls::ui
