// The rough edges a new user hit (issue 17), each through the real window: shortcuts that
// clash with a menu's mnemonic, the viewport's keys after using the Outliner, Local space
// with Y along the bone, rotations in Properties, the wheel in Edit Rig mode, and where
// the export dialog proposes to write.

#include <gtest/gtest.h>

#include <QAction>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QSettings>
#include <QStandardPaths>
#include <QTest>
#include <QTreeWidget>
#include <QWheelEvent>
#include <cmath>
#include <map>

#include "actions/pose_actions.h"
#include "actions/rig_actions.h"
#include "common/eigen_qt.h"
#include "dialogs/export_dialog.h"
#include "docks/outliner_dock.h"
#include "docks/properties_dock.h"
#include "posing_fixture.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

class RoughEdges : public test::WindowFixture {
 protected:
  void SetUp() override {
    WindowFixture::SetUp();
    openExample();
  }
  /// Clicks handle `index`'s row in the Outliner, as a person picking it there.
  void pickInOutliner(int index) {
    QTreeWidget* tree = window_.outliner().tree();
    QTreeWidgetItem* item = window_.outliner().tree()->itemOf(index);
    ASSERT_NE(item, nullptr);
    tree->scrollToItem(item);
    const QPoint at = tree->visualItemRect(item).center();
    QTest::mouseMove(tree->viewport(), at);
    QTest::mouseClick(tree->viewport(), Qt::LeftButton, Qt::NoModifier, at);
    ASSERT_EQ(document().selection(), std::vector<int>{index});
    ASSERT_TRUE(tree->hasFocus()) << "the click gives the tree the focus";
  }
  void wheel(QPoint at, int angle, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QWheelEvent event(at, viewport().mapToGlobal(at), QPoint(), QPoint(0, angle), Qt::NoButton, modifiers, Qt::NoScrollPhase,
                      false);
    QApplication::sendEvent(&viewport(), &event);
  }
  /// The head's bone direction at rest (what Y is in its Local space).
  Eigen::Vector3f boneAxis(int index) {
    const RigHandle& h = document().rig().handles[std::size_t(index)];
    return (h.tail - h.head).normalized();
  }
  Eigen::Vector3d shownAngles() {
    auto& props = window_.properties();
    return {props.rotationSpin(0)->value(), props.rotationSpin(1)->value(), props.rotationSpin(2)->value()};
  }
  void setTwist(int index, float degrees) {
    Pose pose = document().pose();
    pose.locals[std::size_t(index)].rotation = Eigen::Quaternionf(Eigen::AngleAxisf(degrees * kRadians, boneAxis(index)));
    document().setPose(pose, "twist");
  }
  static constexpr float kRadians = 3.14159265f / 180.0f;
};

TEST_F(RoughEdges, NoShortcutIsAMenusMnemonicAndNoTwoMenusShareOne) {
  std::map<QString, QString> mnemonics;  // Alt+letter -> the menu's title
  for (QAction* menu : window_.menuBar()->actions()) {
    if (menu->text().isEmpty()) continue;
    const QKeySequence mnemonic = QKeySequence::mnemonic(menu->text());
    ASSERT_FALSE(mnemonic.isEmpty()) << menu->text().toStdString() << " has no mnemonic";
    const auto [at, added] = mnemonics.emplace(mnemonic.toString(), menu->text());
    EXPECT_TRUE(added) << menu->text().toStdString() << " and " << at->second.toStdString() << " both open with "
                       << mnemonic.toString().toStdString();
  }
  ASSERT_GE(mnemonics.size(), 6u);
  int checked = 0;
  for (QAction* action : window_.findChildren<QAction*>()) {
    for (const QKeySequence& shortcut : action->shortcuts()) {
      ++checked;
      const auto clash = mnemonics.find(shortcut.toString());
      EXPECT_EQ(clash, mnemonics.end()) << action->text().toStdString() << " (" << shortcut.toString().toStdString()
                                        << ") is the mnemonic of the " << clash->second.toStdString() << " menu";
    }
  }
  EXPECT_GT(checked, 20);
}

TEST_F(RoughEdges, AltRResetsTheSelectedHandleFromTheKeyboard) {
  const int head = handle("head");
  Pose pose = document().pose();
  pose.locals[std::size_t(head)].rotation = Eigen::Quaternionf(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitX()));
  document().setPose(pose, "turn");
  document().setSelection({head});
  viewport().setFocus();
  QApplication::processEvents();
  keyToFocused(Qt::Key_R, Qt::AltModifier);
  EXPECT_TRUE(document().pose().locals[std::size_t(head)].rotation.isApprox(Eigen::Quaternionf::Identity(), 1e-6f))
      << "Alt+R did not reset the head";
}

TEST_F(RoughEdges, AfterPickingInTheOutlinerTheViewportsKeysWork) {
  const int head = handle("head");
  pickInOutliner(head);
  const Eigen::Quaternionf before = document().pose().locals[std::size_t(head)].rotation;
  keyToFocused(Qt::Key_R);
  EXPECT_TRUE(viewport().poseTool().busy()) << "R did not start a rotation";
  keyToFocused(Qt::Key_Z);
  keyToFocused(Qt::Key_3);
  keyToFocused(Qt::Key_0);
  keyToFocused(Qt::Key_Return);
  const Eigen::Quaternionf turn = document().pose().locals[std::size_t(head)].rotation * before.inverse();
  EXPECT_NEAR(Eigen::AngleAxisf(turn).angle(), 30.0f * kRadians, 1e-3f);
  EXPECT_FALSE(viewport().poseTool().busy());

  // G and S too, and Tab enters Edit Rig mode.
  pickInOutliner(head);
  keyToFocused(Qt::Key_G);
  EXPECT_TRUE(viewport().poseTool().busy()) << "G did not start a move";
  keyToFocused(Qt::Key_Escape);
  pickInOutliner(head);
  keyToFocused(Qt::Key_S);
  EXPECT_TRUE(viewport().poseTool().busy()) << "S did not start a scale";
  keyToFocused(Qt::Key_Escape);
  EXPECT_FALSE(viewport().poseTool().busy());
  pickInOutliner(head);
  keyToFocused(Qt::Key_Tab);
  EXPECT_TRUE(document().editingRig()) << "Tab did not enter Edit Rig mode";
  keyToFocused(Qt::Key_Tab);
  EXPECT_FALSE(document().editingRig());
}

TEST_F(RoughEdges, WithThePointerOverTheViewportItsKeysWorkButTextFieldsKeepTheirs) {
  const int head = handle("head");
  document().setSelection({head});
  QComboBox* parent = window_.properties().parentCombo();
  parent->setFocus();
  QApplication::processEvents();
  const int parentIndex = parent->currentIndex();
  QTest::mouseMove(&viewport(), viewport().rect().center());
  keyToFocused(Qt::Key_G);
  EXPECT_TRUE(viewport().poseTool().busy()) << "G over the viewport did not start a move";
  keyToFocused(Qt::Key_Escape);
  EXPECT_FALSE(viewport().poseTool().busy());
  EXPECT_EQ(parent->currentIndex(), parentIndex);

  // A text field keeps its keys, pointer over the viewport or not.
  QLineEdit* name = window_.findChild<QLineEdit*>("handleNameEdit");
  ASSERT_NE(name, nullptr);
  name->setFocus();
  name->selectAll();
  QApplication::processEvents();
  QTest::mouseMove(&viewport(), viewport().rect().center());
  keyToFocused(Qt::Key_G);
  keyToFocused(Qt::Key_R);
  EXPECT_FALSE(viewport().poseTool().busy());
  EXPECT_EQ(name->text(), "gr");
  name->setText("head");
}

TEST_F(RoughEdges, InLocalSpaceYRunsAlongTheBoneSoRYYTwists) {
  const int head = handle("head");
  document().setPose(Pose::rest(document().rig().handles.size()), "rest");  // the rest bone is the posed one
  document().setSelection({head});
  window_.findChild<QAction*>("localSpaceAction")->trigger();
  const auto frame = viewport().poseTool().gizmoFrame();
  ASSERT_TRUE(frame);
  EXPECT_TRUE(Eigen::Vector3f(frame->axes.col(1)).isApprox(boneAxis(head), 1e-4f)) << "the gizmo's Y is along the bone";
  EXPECT_TRUE((frame->axes.transpose() * frame->axes).isIdentity(1e-4f));
  EXPECT_NEAR(frame->axes.determinant(), 1.0f, 1e-4f);

  const RigHandle& h = document().rig().handles[std::size_t(head)];
  const Eigen::Vector3f tailBefore = document().globals()[std::size_t(head)] * h.tail;
  QTest::mouseMove(&viewport(), viewport().rect().center());
  viewport().setFocus();
  QApplication::processEvents();
  for (Qt::Key k : {Qt::Key_R, Qt::Key_Y, Qt::Key_Y, Qt::Key_3, Qt::Key_0, Qt::Key_Return}) keyToFocused(k);
  const Eigen::AngleAxisf turn(document().pose().locals[std::size_t(head)].rotation);
  EXPECT_NEAR(turn.angle(), 30.0f * kRadians, 1e-3f);
  EXPECT_GT(std::abs(turn.axis().dot(boneAxis(head))), 0.9999f) << "R Y Y turns about the bone";
  EXPECT_LT((document().globals()[std::size_t(head)] * h.tail - tailBefore).norm(), 1e-4f) << "a twist: the tail stays";
}

TEST_F(RoughEdges, PropertiesShowATwistAsASmallAngleAboutYAndStayContinuous) {
  const int head = handle("head");
  document().setSelection({head});
  setTwist(head, 30.0f);
  Eigen::Vector3d angles = shownAngles();
  EXPECT_NEAR(angles.x(), 0.0, 0.05);
  EXPECT_NEAR(angles.y(), 30.0, 0.05);
  EXPECT_NEAR(angles.z(), 0.0, 0.05);
  // Past 180 degrees the reading goes on from the last one instead of jumping.
  for (float degrees = 40.0f; degrees <= 220.0f; degrees += 15.0f) {
    setTwist(head, degrees);
    angles = shownAngles();
    EXPECT_NEAR(angles.y(), degrees, 0.05) << "at " << degrees;
  }
  // Typing an angle turns the bone about its own axis, relative to the rest pose.
  document().setSelection({});
  setTwist(head, 0.0f);
  document().setSelection({head});
  window_.properties().rotationSpin(1)->setValue(45.0);
  const Eigen::AngleAxisf typed(document().pose().locals[std::size_t(head)].rotation);
  EXPECT_NEAR(typed.angle(), 45.0f * kRadians, 1e-4f);
  EXPECT_GT(typed.axis().dot(boneAxis(head)), 0.9999f);
}

TEST_F(RoughEdges, TheRotationOrderIsSelectableAndKeepsThePose) {
  const int head = handle("head");
  document().setSelection({head});
  auto* order = window_.findChild<QComboBox*>("rotationOrderCombo");
  ASSERT_NE(order, nullptr);
  EXPECT_EQ(order->currentText(), "XYZ");
  for (const char* name : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) EXPECT_GE(order->findText(name), 0) << name;
  auto& props = window_.properties();
  props.rotationSpin(0)->setValue(20.0);
  props.rotationSpin(2)->setValue(35.0);
  const Eigen::Quaternionf xyz = document().pose().locals[std::size_t(head)].rotation;
  const std::size_t steps = std::size_t(document().undoStack()->count());
  order->setCurrentIndex(order->findText("ZYX"));
  emit order->activated(order->currentIndex());
  EXPECT_TRUE(document().pose().locals[std::size_t(head)].rotation.isApprox(xyz, 1e-6f)) << "a new order keeps the pose";
  EXPECT_EQ(std::size_t(document().undoStack()->count()), steps);
  const Eigen::Vector3d zyx = shownAngles();
  EXPECT_GT((zyx - Eigen::Vector3d(20.0, 0.0, 35.0)).norm(), 0.5) << "the same turn reads differently in ZYX";
  // The fields apply in the new order: away and back to the shown angles is the same pose.
  props.rotationSpin(1)->setValue(zyx.y() + 10.0);
  EXPECT_FALSE(document().pose().locals[std::size_t(head)].rotation.isApprox(xyz, 1e-3f));
  props.rotationSpin(1)->setValue(zyx.y());
  EXPECT_TRUE(document().pose().locals[std::size_t(head)].rotation.isApprox(xyz, 5e-4f)) << "the fields show 2 decimals";
}

TEST_F(RoughEdges, InEditRigModeTheWheelZoomsAndCtrlWheelSetsTheRadius) {
  window_.rigActions().editAction()->trigger();
  ASSERT_TRUE(document().editingRig());
  const int spine = handle("spine");
  const QPoint over = handlePixel(spine);
  QTest::mouseMove(&viewport(), over);
  QTest::mouseMove(&viewport(), over + QPoint(1, 0));
  const float radius = document().rig().handles[std::size_t(spine)].radius;
  const float distance = viewport().camera().distance();
  wheel(over, 120);
  EXPECT_FLOAT_EQ(document().rig().handles[std::size_t(spine)].radius, radius) << "the wheel must not change the radius";
  EXPECT_LT(viewport().camera().distance(), distance) << "the wheel zooms";
  const QPoint now = handlePixel(spine);
  QTest::mouseMove(&viewport(), now);
  QTest::mouseMove(&viewport(), now + QPoint(1, 0));
  const float zoomed = viewport().camera().distance();
  wheel(now + QPoint(1, 0), 120, Qt::ControlModifier);
  EXPECT_NEAR(document().rig().handles[std::size_t(spine)].radius, radius * 1.1f, 1e-5f) << "Ctrl+wheel sets the radius";
  EXPECT_FLOAT_EQ(viewport().camera().distance(), zoomed);
}

TEST_F(RoughEdges, TheExportDialogProposesAWritableFolderAndRemembersTheLastChoice) {
  QSettings().remove("export/path");
  ASSERT_TRUE(waitForWeights());
  auto& exports = window_.exports();
  const auto proposedFolder = [&] {
    exports.exportGltfAction()->trigger();
    ExportDialog* dialog = exports.exportDialog();
    EXPECT_NE(dialog, nullptr);
    if (!dialog) return QString();
    const QString folder = QFileInfo(dialog->path()).absolutePath();
    dialog->close();
    QApplication::processEvents();
    return folder;
  };
  // A project in a folder it can write: that folder.
  const auto dir = test::scratchDir("gui_rough_edges_export");
  const QString project = toQString(dir / "walk.posemls");
  document().saveAs(project);
  EXPECT_EQ(proposedFolder(), QFileInfo(project).absolutePath());
  // The folder went away (an unplugged drive, a read-only share): the user's documents.
  std::filesystem::remove_all(dir);
  QString documents = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  if (!QFileInfo(documents).isDir()) documents = QDir::homePath();  // no Documents folder: home
  EXPECT_EQ(proposedFolder(), QDir(documents).absolutePath());
  // The last folder chosen is proposed next time.
  const auto chosen = test::scratchDir("gui_rough_edges_export_chosen");
  exports.exportGltfAction()->trigger();
  ExportDialog* dialog = exports.exportDialog();
  ASSERT_NE(dialog, nullptr);
  dialog->setPath(toQString(chosen / "walk.glb"));
  dialog->startExport();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !dialog->exporting(); }, 60000));
  ASSERT_TRUE(dialog->lastReport()) << dialog->lastError().toStdString();
  dialog->close();
  QApplication::processEvents();
  EXPECT_EQ(proposedFolder(), QDir(toQString(chosen)).absolutePath());
  QSettings().remove("export/path");
  // Export Pose as Mesh as well: the documents folder first, then the last choice.
  QSettings().remove("export/poseMeshFolder");
  QString offered;
  exports.setSaveFileChooser([&](const QString&, const QString& suggested, const QString&) {
    offered = suggested;
    return toQString(chosen / "pose.obj");
  });
  exports.exportPoseAction()->trigger();
  EXPECT_EQ(QFileInfo(offered).absolutePath(), QDir(documents).absolutePath());
  EXPECT_TRUE(std::filesystem::exists(chosen / "pose.obj"));
  exports.exportPoseAction()->trigger();
  EXPECT_EQ(QFileInfo(offered).absolutePath(), QDir(toQString(chosen)).absolutePath());
  QSettings().remove("export/poseMeshFolder");
}

}  // namespace
}  // namespace posemls::ui
