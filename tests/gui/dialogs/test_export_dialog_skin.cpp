// File > Export glTF with a skin: the choice made with the keyboard on the dialog's Skin
// and Correctives boxes reaches the export, the file validates and plays back as
// reported, and the choice is remembered.

#include <gtest/gtest.h>

#include <QComboBox>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTest>

#include "common/eigen_qt.h"
#include "dialogs/export_dialog.h"
#include "figure_scene.h"
#include "gltf_skin_playback.h"
#include "gltf_validator.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/project/project.h"
#include "test_clips.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

TEST(ExportDialogSkin, ASkinChosenWithTheKeyboardIsExportedAndRemembered) {
  const test::FigureScene& s = test::smallFigureScene();
  const Clip clip = test::swingClip(s.rig, 11, 31, 25.0f);
  const auto file = test::scratchDir("gui_export_skin") / "figure.glb";
  {
    ExportDialog dialog(s.mesh, *s.deformer, s.rig, {clip}, toQString(file));
    dialog.setPath(toQString(file));
    dialog.setOptions({});
    auto* skin = dialog.findChild<QComboBox*>(QStringLiteral("exportSkin"));
    auto* correctives = dialog.findChild<QComboBox*>(QStringLiteral("exportCorrectives"));
    ASSERT_TRUE(skin && correctives);
    EXPECT_FALSE(correctives->isEnabled()) << "correctives only with a skin";
    dialog.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&dialog));
    skin->setFocus();
    QTest::keyClick(skin, Qt::Key_Down);  // None -> 4 influences
    EXPECT_EQ(skin->currentData().toInt(), 4);
    EXPECT_TRUE(correctives->isEnabled());
    correctives->setFocus();
    QTest::keyClick(correctives, Qt::Key_Down);  // None -> compressed
    EXPECT_TRUE(dialog.sizeEstimate().contains("corrective")) << dialog.sizeEstimate().toStdString();
    QSignalSpy exported(&dialog, &ExportDialog::exported);
    QTest::mouseClick(dialog.exportButton(), Qt::LeftButton);
    ASSERT_TRUE(QTest::qWaitFor([&] { return !dialog.exporting(); }, 60000));
    ASSERT_EQ(exported.count(), 1) << dialog.lastError().toStdString();
    const ExportReport& report = *dialog.lastReport();
    EXPECT_EQ(report.joints, s.rig.handles.size());
    EXPECT_LE(report.maxError, report.errorBound);
    EXPECT_VALID_GLTF(file);
    const auto model = test::loadGltfModel(file);
    const auto playback = test::loadSkinnedPlayback(model);
    std::vector<Eigen::Vector3f> expected(s.mesh.vertexCount());
    evaluateFrame(*s.deformer, s.rig, clip, 6.0, expected);
    EXPECT_LE(test::maxDistance(playback.positionsAt(6.0 / 30.0), expected), report.errorBound * 1.01);
  }
  ExportDialog again(s.mesh, *s.deformer, s.rig, {clip}, toQString(file));
  EXPECT_TRUE(again.options().skin.enabled);
  EXPECT_EQ(again.options().skin.correctives, Correctives::Compressed);
  QSettings().remove(QStringLiteral("export/skinInfluences"));  // the other dialog tests expect morph targets
  QSettings().remove(QStringLiteral("export/correctives"));
}

}  // namespace
}  // namespace posemls::ui
