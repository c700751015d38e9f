#pragma once
// Work the user waits for (opening a file, fitting a template) run on a worker thread
// while the event loop goes on: the window repaints and stays responsive, a window-modal
// progress dialog with Cancel appears after a moment. Reads like a plain call: it returns
// when the work has ended, and rethrows what the work threw.

#include <QString>

#include "common/background_task.h"

class QWidget;

namespace posemls::ui {

/// Runs `work` on a worker thread, serving events until it ends. Rethrows the work's
/// exception on the calling (GUI) thread; throws posemls::Cancelled if the user cancelled.
void runWithProgress(QWidget* parent, const QString& label, const BackgroundTask::Work& work);

/// How many runWithProgress calls are waiting now (nested ones included): the window
/// refuses to start other such work meanwhile; tests see that events ran during one.
int progressWaitsRunning();

}  // namespace posemls::ui
