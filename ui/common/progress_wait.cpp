#include "common/progress_wait.h"

#include <QApplication>
#include <QEventLoop>
#include <QPointer>
#include <QProgressDialog>
#include <QTimer>
#include <cmath>
#include <exception>

#include "posemls/base/progress.h"

namespace posemls::ui {

namespace {
int waitsRunning = 0;
constexpr int kShowDialogAfterMs = 400;  // quick work never flashes a dialog
}  // namespace

int progressWaitsRunning() { return waitsRunning; }

void runWithProgress(QWidget* parent, const QString& label, const BackgroundTask::Work& work) {
  BackgroundTask task;
  QProgressDialog dialog(label, QObject::tr("Cancel"), 0, 100, parent);
  dialog.setObjectName("progressWaitDialog");
  dialog.setWindowModality(Qt::WindowModal);
  dialog.setMinimumDuration(kShowDialogAfterMs);
  dialog.setAutoClose(false);
  dialog.setAutoReset(false);
  dialog.setValue(0);
  QTimer::singleShot(kShowDialogAfterMs, &dialog, [&dialog] {
    if (!dialog.wasCanceled()) dialog.show();  // also for work that reports no progress
  });
  QObject::connect(&task, &BackgroundTask::progressed, &dialog,
                   [&dialog](double fraction) { dialog.setValue(int(std::lround(100.0 * fraction))); });
  QObject::connect(&dialog, &QProgressDialog::canceled, &task, &BackgroundTask::cancel);

  std::exception_ptr failure;
  bool cancelled = false;
  QEventLoop loop;
  task.start(
      [&work, &failure](const ProgressCallback& progress) {
        try {
          work(progress);
        } catch (const Cancelled&) {
          throw;
        } catch (...) {
          failure = std::current_exception();  // rethrown on the GUI thread with its own type
        }
      },
      [&](const QString&, bool wasCancelled) {
        cancelled = wasCancelled;
        loop.quit();
      });
  const QPointer<QWidget> focused = QApplication::focusWidget();
  ++waitsRunning;
  loop.exec();
  --waitsRunning;
  if (dialog.isVisible()) {
    // The keys go back where they went before the dialog took them (the viewport, say).
    dialog.hide();
    if (parent) parent->window()->activateWindow();
    if (focused) focused->setFocus(Qt::OtherFocusReason);
  }
  if (failure) std::rethrow_exception(failure);
  if (cancelled) throw Cancelled();
}

}  // namespace posemls::ui
