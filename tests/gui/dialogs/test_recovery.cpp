// Crash recovery: autosaves write a valid project; a file left by a dead process is
// offered at the next start; a clean exit leaves nothing; an interrupted autosave keeps
// the previous recovery file.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <QSignalSpy>
#include <QTest>

#include "common/eigen_qt.h"
#include "dialogs/recovery.h"
#include "posemls/base/atomic_file.h"
#include "posemls/project/project.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

Project exampleProject() { return loadProject(test::sourceDir() / "examples" / "01_figure_wave" / "figure_wave.posemls"); }

/// A process id that is certainly not running: a child that has exited and been reaped.
qint64 deadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  return child;
}

TEST(Recovery, AFileLeftByADeadProcessIsOfferedAndOpens) {
  const QString folder = toQString(test::scratchDir("recovery_orphan"));
  Project project = exampleProject();
  project.currentFrame = 17;
  const qint64 crashed = deadPid();
  RecoveryStore(folder, crashed).write(project, "/home/me/shot.posemls");

  const RecoveryStore store(folder);  // this process, at its next start
  const auto orphans = store.orphans();
  ASSERT_EQ(orphans.size(), 1u);
  EXPECT_EQ(orphans[0].pid, crashed);
  EXPECT_EQ(orphans[0].originalPath, "/home/me/shot.posemls");
  EXPECT_TRUE(orphans[0].savedAt.isValid());
  const Project recovered = loadProject(toPath(orphans[0].recoveryPath));
  EXPECT_EQ(recovered.currentFrame, 17);
  EXPECT_EQ(recovered.clip().tracks.size(), project.clip().tracks.size());
  RecoveryStore::remove(orphans[0]);
  EXPECT_TRUE(store.orphans().empty());
}

TEST(Recovery, ARunningProcessesFileIsNotAnOrphan) {
  const QString folder = toQString(test::scratchDir("recovery_running"));
  const RecoveryStore mine(folder);
  mine.write(exampleProject(), {});
  EXPECT_TRUE(mine.orphans().empty()) << "our own file";
  RecoveryStore(folder, getppid()).write(exampleProject(), {});  // a live process
  EXPECT_TRUE(mine.orphans().empty());
  mine.discard();
  EXPECT_FALSE(QFileInfo::exists(mine.recoveryPath()));
}

TEST(Recovery, MeshPathsAreStoredAbsolute) {
  const auto dir = test::scratchDir("recovery_mesh_path");
  Project project = exampleProject();
  project.mesh.builtinFigure = false;
  project.mesh.path = "meshes/arm.obj";
  const RecoveryStore store(toQString(dir / "recovery"), deadPid());
  store.write(project, toQString(dir / "shots" / "shot.posemls"));
  const Project recovered = loadProject(toPath(store.recoveryPath()));
  EXPECT_EQ(recovered.mesh.path, (dir / "shots" / "meshes" / "arm.obj").string());
}

TEST(Recovery, AnInterruptedAutosaveKeepsThePreviousRecoveryFile) {
  const QString folder = toQString(test::scratchDir("recovery_interrupted"));
  const RecoveryStore store(folder, deadPid());
  Project project = exampleProject();
  project.currentFrame = 5;
  store.write(project, {});
  project.currentFrame = 9;
  setWriteFaultForTesting(200);
  EXPECT_THROW(store.write(project, {}), Error);
  setWriteFaultForTesting(std::nullopt);
  EXPECT_EQ(loadProject(toPath(store.recoveryPath())).currentFrame, 5);
}

TEST(Recovery, TheAutosaverSavesOnlyUnsavedChangesAndReportsFailures) {
  int saves = 0;
  bool modified = false;
  bool fail = false;
  Autosaver autosaver(
      [&] {
        if (fail) throw Error("disk full");
        ++saves;
      },
      [&] { return modified; });
  QString error;
  autosaver.setErrorHandler([&](const QString& message) { error = message; });
  autosaver.setInterval(std::chrono::milliseconds(20));
  QTest::qWait(80);
  EXPECT_EQ(saves, 0) << "nothing to save";
  modified = true;
  EXPECT_TRUE(QTest::qWaitFor([&] { return saves >= 2; }, 2000));
  fail = true;
  autosaver.saveNow();
  EXPECT_EQ(error, "disk full");
}

}  // namespace
}  // namespace posemls::ui
