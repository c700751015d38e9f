// Work the user waits for runs off the GUI thread: opening a project or a mesh, fitting
// a template. Asserted without the clock (a wall-clock bound fails on a loaded machine):
// events queued while the work runs are serviced before it ends, and the document
// changes only once it has ended. Cancel (the progress dialog's button, clicked as a
// person would) leaves the document as it was and reports no error.

#include <gtest/gtest.h>

#include <QProgressDialog>
#include <QPushButton>
#include <QTest>
#include <functional>

#include "actions/rig_actions.h"
#include "common/progress_wait.h"
#include "hard_meshes.h"
#include "posing_fixture.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

/// Posts itself to the window's event queue again and again while a runWithProgress
/// waits, calling `each` every time: it counts how often the GUI thread came round.
class WaitProbe {
 public:
  explicit WaitProbe(std::function<void()> each = {}) : each_(std::move(each)) { post(); }
  int serviced() const { return serviced_; }

 private:
  void post() {
    QMetaObject::invokeMethod(
        &context_,  // its own: a call still queued when the probe goes is dropped with it
        [this] {
          if (progressWaitsRunning() == 0) {
            if (serviced_ == 0) post();  // the wait has not begun yet
            return;
          }
          ++serviced_;
          if (each_) each_();
          post();
        },
        Qt::QueuedConnection);
  }
  QObject context_;
  std::function<void()> each_;
  int serviced_ = 0;
};

class ResponsiveWork : public test::WindowFixture {};

TEST_F(ResponsiveWork, OpeningAProjectServicesEventsAndChangesTheDocumentOnlyAtTheEnd) {
  document().openFigure();
  bool changedEarly = false;
  WaitProbe probe([&] { changedEarly |= !document().filePath().isEmpty(); });
  ASSERT_TRUE(window_.openFile(QStringLiteral(POSEMLS_EXAMPLE_PROJECT)));
  EXPECT_GE(probe.serviced(), 3) << "the window serviced no events while the project was read";
  EXPECT_FALSE(changedEarly) << "the document changed before the reading ended";
  EXPECT_FALSE(document().rig().handles.empty());
  EXPECT_NE(document().deformer(), nullptr) << "the weights came with the project";
}

TEST_F(ResponsiveWork, CancellingTheOpeningOfABigMeshLeavesTheDocumentAsItWas) {
  openExample();
  const QString before = document().filePath();
  // Big enough that the progress dialog shows before the reading ends.
  const auto file = test::scratchDir("gui_responsive_work") / "armadillo_x2.ply";
  saveMesh(test::subdivided(test::subdivided(loadMesh(test::sharedMesh("armadillo.obj")))), file);
  bool clicked = false;
  WaitProbe probe([&] {
    auto* dialog = window_.findChild<QProgressDialog*>("progressWaitDialog");
    if (clicked || !dialog || !dialog->isVisible()) return;
    auto* cancel = dialog->findChild<QPushButton*>();
    ASSERT_NE(cancel, nullptr);
    QTest::mouseClick(cancel, Qt::LeftButton);
    clicked = true;
  });
  EXPECT_FALSE(window_.openFile(toQString(file)));
  ASSERT_TRUE(clicked) << "the progress dialog never showed (read in " << probe.serviced() << " event rounds)";
  EXPECT_EQ(document().filePath(), before) << "cancelled: the example stays open";
  EXPECT_FALSE(document().rig().handles.empty());
  EXPECT_TRUE(errors_.isEmpty()) << "a cancel is not an error";
}

TEST_F(ResponsiveWork, FittingATemplateServicesEvents) {
  document().setMesh(loadMesh(test::sharedMesh("human_man.obj")), {}, "human");
  WaitProbe probe;
  ASSERT_TRUE(window_.rigActions().loadTemplate(QStringLiteral(POSEMLS_RIGS_DIR) + "/biped.json"));
  // Any event serviced during the wait shows the loop runs (a blocking fit services none);
  // how many depends on how long the fit takes on the machine of the day (2 under load).
  EXPECT_GE(probe.serviced(), 1) << "the window serviced no events while fitting";
  EXPECT_GT(document().rig().handles.size(), 10u);
}

}  // namespace
}  // namespace posemls::ui
