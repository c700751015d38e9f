// A rigged glTF opened in the window (issue 35), as a person does it: File > Open on the
// shared CesiumMan asks whether to use its skeleton; yes gives its 19 bones as the rig
// and its walk as the clip, which the arrow keys step through after a dock had the focus;
// no opens the bare mesh.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QInputDialog>
#include <QPushButton>
#include <QTimer>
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
  /// A window manager gives a new dialog the keyboard; Xvfb and offscreen have none.
  /// (qWaitForWindowActive would pass at once: a dialog shares its parent's activation.)
  static bool activate(QDialog& dialog) {
    dialog.activateWindow();
    return QTest::qWaitFor([&] { return QApplication::activeWindow() == &dialog; });
  }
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
// mapping dialog proposes CMU's joints, the person changes one bone's by the keyboard,
// ticks "Keep planted feet still" with Space and presses OK; the clip is added and shown
// with IK chains made for the feet, listed in the timeline's clip box, one undo step.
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
    // Run as the window runs it (modal, so it has the keyboard), the person acting once it is up.
    QTimer::singleShot(0, &dialog, [&] {
    shown = true;
    auto& mapping = dynamic_cast<MotionMappingDialog&>(dialog);
    QComboBox* spine = mapping.jointBox("spine");
    EXPECT_EQ(spine->currentText().toStdString(), "Spine") << "proposed from the CMU names";
    EXPECT_EQ(mapping.jointBox("thigh.L")->currentText().toStdString(), "LeftUpLeg");
    EXPECT_TRUE(activate(dialog));
    spine->setFocus();
    QTest::keyClick(spine, Qt::Key_Up);  // the joint before Spine in the file: LowerBack
    EXPECT_EQ(spine->currentText().toStdString(), "LowerBack");
    auto* plant = dialog.findChild<QCheckBox*>("plantFeet");
    plant->setFocus();
    QTest::keyClick(plant, Qt::Key_Space);
    EXPECT_TRUE(mapping.plantFeet());
    QPushButton* ok = dialog.findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok);
    QTest::mouseClick(ok, Qt::LeftButton);
    });
    return dialog.exec();
  });
  window_.motions().importMotionAction()->trigger();
  ASSERT_TRUE(shown);
  ASSERT_EQ(document().project()->clips.size(), 2u);
  EXPECT_EQ(document().project()->activeClip, 1);
  EXPECT_EQ(document().clip().name, "cmu_12_01_walk");
  EXPECT_NEAR(document().clip().fps, 120.0, 0.01);
  EXPECT_TRUE(document().clip().tracks.count("spine"));
  ASSERT_EQ(document().rig().ikChains.size(), 2u) << "a chain made for each foot";
  EXPECT_TRUE(document().clip().tracks.count(document().rig().ikChains[0].name)) << "the planted targets keyed";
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
  EXPECT_TRUE(document().rig().ikChains.empty()) << "the feet's chains go with the import";
  EXPECT_EQ(clips->count(), 1);
}

// File > Import Motion from a glTF of two animations onto CesiumMan's own skin rig: the
// person picks the second in the choice by the keyboard, then OKs the mapping (every bone
// by its joint's name); the clip comes in under the animation's name.
TEST_F(RiggedImport, ImportingAGltfAnimationAsksWhichOne) {
  if (!QFileInfo::exists(cesiumMan())) GTEST_SKIP() << "needs the shared CesiumMan";
  window_.setSkinQuestion([](const QString&) { return true; });
  ASSERT_TRUE(window_.openFile(cesiumMan()));
  ASSERT_TRUE(waitForWeights());
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(test::sharedMesh("../anim/CesiumMan.gltf")));
  doc["animations"][0]["name"] = "walk";
  doc["animations"].push_back(doc["animations"][0]);
  doc["animations"][1]["name"] = "stroll";
  const auto dir = test::scratchDir("gui_import_gltf_motion");
  std::ofstream(dir / "two.gltf") << doc.dump();
  useADockThenTheView();

  window_.motions().setPathChooser([&] { return toQString(dir / "two.gltf"); });
  QStringList seen;
  window_.motions().setDialogRunner([&](QDialog& dialog) {
    QTimer::singleShot(0, &dialog, [&] {
    seen << dialog.objectName();
    EXPECT_TRUE(activate(dialog));
    if (auto* choice = dynamic_cast<QInputDialog*>(&dialog)) {
      EXPECT_EQ(choice->comboBoxItems(), (QStringList{"walk", "stroll"}));
      auto* box = choice->findChild<QComboBox*>();
      box->setFocus();
      QTest::keyClick(box, Qt::Key_Down);
    } else {
      const MotionMapping mapping = dynamic_cast<MotionMappingDialog&>(dialog).mapping();
      EXPECT_EQ(mapping.pairs.size(), 19u) << "the skin's joints by name";
    }
    QTest::mouseClick(dialog.findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok), Qt::LeftButton);
    });
    return dialog.exec();
  });
  window_.motions().importMotionAction()->trigger();
  EXPECT_EQ(seen, (QStringList{"motionAnimationChoice", "motionMappingDialog"}));
  ASSERT_EQ(document().project()->clips.size(), 2u);
  EXPECT_EQ(document().clip().name, "stroll");
  EXPECT_NEAR(document().clip().fps, 30.0, 1e-9);
  window_.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window_));
}

}  // namespace
}  // namespace posemls::ui
