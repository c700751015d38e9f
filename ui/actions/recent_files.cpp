#include "actions/recent_files.h"

#include <QAction>
#include <QDir>
#include <QFileInfo>
#include <QMenu>
#include <QSettings>

namespace posemls::ui {

namespace {
const QString kRecentFilesKey = QStringLiteral("recentFiles");
}

RecentFiles::RecentFiles(QMenu* menu, QObject* parent) : QObject(parent), menu_(menu) {
  files_ = QSettings().value(kRecentFilesKey).toStringList();
  while (files_.size() > kMax) files_.removeLast();
  rebuild();
}

void RecentFiles::add(const QString& path) {
  if (path.isEmpty()) return;
  files_.removeAll(path);
  files_.prepend(path);
  while (files_.size() > kMax) files_.removeLast();
  rebuild();
  save();
}

void RecentFiles::remove(const QString& path) {
  if (files_.removeAll(QFileInfo(path).absoluteFilePath()) + files_.removeAll(path) == 0) return;
  rebuild();
  save();
}

void RecentFiles::clear() {
  files_.clear();
  rebuild();
  save();
}

void RecentFiles::save() const { QSettings().setValue(kRecentFilesKey, files_); }

void RecentFiles::rebuild() {
  menu_->clear();
  for (int i = 0; i < files_.size(); ++i) {
    const QString path = files_[i];
    const QString label = i < 9 ? tr("&%1 %2").arg(i + 1).arg(QFileInfo(path).fileName()) : QFileInfo(path).fileName();
    QAction* action = menu_->addAction(label);
    action->setToolTip(QDir::toNativeSeparators(path));
    action->setStatusTip(QDir::toNativeSeparators(path));
    connect(action, &QAction::triggered, this, [this, path] { emit openRequested(path); });
  }
  if (!files_.isEmpty()) menu_->addSeparator();
  QAction* clearAction = menu_->addAction(tr("&Clear Menu"));
  clearAction->setEnabled(!files_.isEmpty());
  connect(clearAction, &QAction::triggered, this, &RecentFiles::clear);
  menu_->setEnabled(!files_.isEmpty());
}

}  // namespace posemls::ui
