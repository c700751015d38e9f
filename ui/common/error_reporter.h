#pragma once
// How the window's parts report failures: a callback taking a title (what failed) and
// core's message, and a helper that runs an action and reports what it throws.

#include <QString>
#include <exception>
#include <functional>

#include "posemls/base/errors.h"
#include "posemls/base/progress.h"

namespace posemls::ui {

/// Shows an error to the user: `title` says what failed, `message` is core's text.
using ErrorReporter = std::function<void(const QString& title, const QString& message)>;

/// Runs `action`; any exception becomes a report titled `title`, except Cancelled (the
/// user stopped it: nothing to report). True if nothing was thrown.
inline bool runGuarded(const ErrorReporter& report, const QString& title, const std::function<void()>& action) {
  try {
    action();
    return true;
  } catch (const posemls::Cancelled&) {
  } catch (const posemls::Error& e) {
    if (report) report(title, QString::fromStdString(e.what()));
  } catch (const std::exception& e) {
    if (report) report(title, QStringLiteral("Unexpected error: %1").arg(QString::fromStdString(e.what())));
  }
  return false;
}

}  // namespace posemls::ui
