// The main window: it starts on the figure, shows counts in the status bar, reports
// bad files through its error reporter (no blocking dialog), keeps recent files and
// opens dropped files.

#include <gtest/gtest.h>

#include <QLabel>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QRegularExpression>
#include <QSettings>
#include <QTest>
#include <QUrl>

#include "document/display_state.h"
#include "document/document.h"
#include "gui_test_support.h"
#include "viewport/viewport.h"
#include "window/main_window.h"

namespace posemls::ui {
namespace {

struct Report {
  QString title;
  QString message;
};

// A window whose errors are recorded instead of shown in a modal box.
struct TestWindow {
  TestWindow() {
    window.setErrorReporter([this](const QString& title, const QString& message) { reports.push_back({title, message}); });
    window.setSaveQuestion([](const QString&) { return QMessageBox::Discard; });  // never a modal question
  }
  MainWindow window;
  std::vector<Report> reports;
};

QString statusText(MainWindow& window, const char* name) {
  auto* label = window.findChild<QLabel*>(name);
  return label ? label->text() : QString("<no label %1>").arg(name);
}

QStringList menuTitles(MainWindow& window) {
  QStringList titles;
  for (QAction* action : window.menuBar()->actions()) {
    if (action->isVisible()) titles << action->text().remove('&');
  }
  return titles;
}

TEST(MainWindow, StartsOnTheExampleProjectWithItsVertexCountInTheStatusBar) {
  TestWindow t;
  t.window.openStartupFile({});
  const auto vertices = t.window.document().restMesh().vertexCount();
  EXPECT_GT(vertices, 10000u) << "the bundled figure";
  // examples/01_figure_wave: the bundled figure with its rig, shown posed at the project's frame.
  EXPECT_TRUE(t.window.document().filePath().endsWith("figure_wave.posemls")) << t.window.document().filePath().toStdString();
  ASSERT_NE(t.window.document().project(), nullptr);
  EXPECT_TRUE(t.window.document().project()->mesh.builtinFigure);
  EXPECT_NE(t.window.document().display().positions(), t.window.document().restMesh().positions) << "posed, not at rest";
  EXPECT_TRUE(statusText(t.window, "meshStatusLabel").contains(QLocale().toString(qulonglong(vertices)) + " vertices"))
      << statusText(t.window, "meshStatusLabel").toStdString();
  EXPECT_TRUE(QRegularExpression("^deform: [0-9.]+ ms$").match(statusText(t.window, "deformTimeLabel")).hasMatch())
      << "the posed figure was deformed: " << statusText(t.window, "deformTimeLabel").toStdString();
  EXPECT_TRUE(t.window.windowTitle().contains("figure")) << t.window.windowTitle().toStdString();
  EXPECT_TRUE(t.reports.empty());
}

TEST(MainWindow, ShowsTheDeformTime) {
  TestWindow t;
  t.window.showDeformTime(3.25);
  EXPECT_EQ(statusText(t.window, "deformTimeLabel"), "deform: 3.25 ms");
  t.window.showDeformTime(std::nan(""));
  EXPECT_EQ(statusText(t.window, "deformTimeLabel"), QString("deform: %1 ms").arg(QChar(0x2013)));
}

TEST(MainWindow, HasTheMenusThatHaveActions) {
  TestWindow t;
  EXPECT_EQ(menuTitles(t.window), QStringList({"File", "Edit", "Rig", "Pose", "View", "Playback", "Help"}));
  // A menu shows while it has an action.
  const QList<QAction*> actions = t.window.rigMenu()->actions();
  for (QAction* action : actions) t.window.rigMenu()->removeAction(action);
  EXPECT_FALSE(menuTitles(t.window).contains("Rig"));
  t.window.rigMenu()->addActions(actions);
  EXPECT_TRUE(menuTitles(t.window).contains("Rig"));
}

TEST(MainWindow, ABadFileIsReportedWithCoresMessageAndTheSceneKept) {
  const auto dir = test::scratchDir("gui_main_window_bad");
  const QString bad = test::writeTextFile(dir / "broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");  // index out of range
  TestWindow t;
  t.window.document().setMesh(test::uvSphere(8, 12), {}, "ball");
  const auto vertices = t.window.document().restMesh().vertexCount();
  EXPECT_FALSE(t.window.openFile(bad));
  ASSERT_EQ(t.reports.size(), 1u);
  EXPECT_TRUE(t.reports[0].title.contains("open")) << t.reports[0].title.toStdString();
  EXPECT_TRUE(t.reports[0].message.contains("broken.obj")) << t.reports[0].message.toStdString();
  EXPECT_EQ(t.window.document().restMesh().vertexCount(), vertices) << "the scene is kept";
  EXPECT_FALSE(t.window.recentFiles().contains(bad));
}

TEST(MainWindow, AMissingStartupFileFallsBackToTheFigure) {
  TestWindow t;
  t.window.openStartupFile("/nonexistent/ghost.ply");
  ASSERT_EQ(t.reports.size(), 1u);
  EXPECT_TRUE(t.reports[0].message.contains("ghost.ply")) << t.reports[0].message.toStdString();
  EXPECT_GT(t.window.document().restMesh().vertexCount(), 10000u);
}

TEST(MainWindow, OpenedFilesBecomeRecentAndPersist) {
  const auto dir = test::scratchDir("gui_main_window_recent");
  const QString a = test::writeTextFile(dir / "a.obj", test::triangleObj());
  const QString b = test::writeTextFile(dir / "b.obj", test::triangleObj());
  {
    TestWindow t;
    ASSERT_TRUE(t.window.openFile(a));
    ASSERT_TRUE(t.window.openFile(b));
    ASSERT_TRUE(t.window.openFile(a));
    EXPECT_EQ(t.window.document().restMesh().vertexCount(), 3u);
    EXPECT_TRUE(statusText(t.window, "meshStatusLabel").startsWith("3 vertices, 1 triangles"));
    ASSERT_GE(t.window.recentFiles().size(), 2);
    EXPECT_TRUE(t.window.recentFiles()[0].endsWith("a.obj"));
    EXPECT_TRUE(t.window.recentFiles()[1].endsWith("b.obj"));
    EXPECT_EQ(t.window.recentFiles().count(t.window.recentFiles()[0]), 1) << "no duplicates";
    EXPECT_TRUE(t.reports.empty());
  }
  TestWindow again;  // a new session reads them back
  ASSERT_GE(again.window.recentFiles().size(), 2);
  EXPECT_TRUE(again.window.recentFiles()[0].endsWith("a.obj"));
}

TEST(MainWindow, GeometryPersistsAcrossSessions) {
  {
    TestWindow t;
    t.window.resize(760, 600);  // inside the offscreen platform's 800 x 800 screen
    t.window.close();  // writes the settings
  }
  TestWindow again;
  EXPECT_EQ(again.window.size(), QSize(760, 600));
}

TEST(MainWindow, DroppingAMeshFileOpensIt) {
  const auto dir = test::scratchDir("gui_main_window_drop");
  const QString path = test::writeTextFile(dir / "dropped.obj", test::triangleObj());
  TestWindow t;
  t.window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&t.window));

  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(path)});
  const QPointF at(t.window.width() / 2, t.window.height() / 2);
  QDragEnterEvent enter(at.toPoint(), Qt::CopyAction, &mime, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(&t.window, &enter);
  EXPECT_TRUE(enter.isAccepted());
  QDropEvent drop(at, Qt::CopyAction, &mime, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(&t.window, &drop);
  EXPECT_TRUE(drop.isAccepted());
  ASSERT_TRUE(QTest::qWaitFor([&] { return t.window.document().displayName() == "dropped.obj"; }, 2000));
  EXPECT_EQ(t.window.document().restMesh().vertexCount(), 3u);

  QMimeData text;
  text.setUrls({QUrl::fromLocalFile(ui::toQString(dir / "notes.txt"))});
  QDragEnterEvent refused(at.toPoint(), Qt::CopyAction, &text, Qt::NoButton, Qt::NoModifier);
  refused.setAccepted(false);
  QApplication::sendEvent(&t.window, &refused);
  EXPECT_FALSE(refused.isAccepted()) << "only files the document reads are accepted";
}

}  // namespace
}  // namespace posemls::ui
