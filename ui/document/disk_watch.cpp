#include "document/disk_watch.h"

#include <QFileInfo>
#include <QSet>
#include <vector>

#include "common/eigen_qt.h"
#include "posemls/base/errors.h"
#include "posemls/project/project.h"

namespace posemls::ui {

DiskWatch::DiskWatch(QObject* parent) : QObject(parent) {
  // An atomic save renames a new file over the old one: the file's watch ends and its
  // folder changes, so both lead to a fresh look at every tracked file.
  connect(&watcher_, &QFileSystemWatcher::fileChanged, this, &DiskWatch::recheck);
  connect(&watcher_, &QFileSystemWatcher::directoryChanged, this, &DiskWatch::recheck);
}

void DiskWatch::track(const QString& project, const QString& mesh) {
  if (!watcher_.files().isEmpty()) watcher_.removePaths(watcher_.files());
  if (!watcher_.directories().isEmpty()) watcher_.removePaths(watcher_.directories());
  known_.clear();
  project_ = project.isEmpty() ? QString() : QFileInfo(project).absoluteFilePath();
  QSet<QString> folders;
  for (const QString& path : {project, mesh}) {
    if (path.isEmpty()) continue;
    const QString absolute = QFileInfo(path).absoluteFilePath();
    known_[absolute] = stampOf(absolute);
    if (QFileInfo::exists(absolute)) watcher_.addPath(absolute);
    folders.insert(QFileInfo(absolute).absolutePath());
  }
  for (const QString& folder : folders) watcher_.addPath(folder);
}

void DiskWatch::acknowledge(const QString& path) {
  const QString absolute = QFileInfo(path).absoluteFilePath();
  if (known_.count(absolute)) known_[absolute] = stampOf(absolute);
}

bool DiskWatch::changedOnDisk(const QString& path) const {
  const auto it = known_.find(QFileInfo(path).absoluteFilePath());
  return it != known_.end() && !(stampOf(it->first) == it->second);
}

DiskWatch::Stamp DiskWatch::stampOf(const QString& path) const {
  Stamp stamp;
  const QFileInfo info(path);
  if (!info.exists() || !info.isFile()) return stamp;
  stamp.exists = true;
  stamp.size = info.size();
  stamp.modified = info.lastModified();
  if (path == project_) {
    try {
      stamp.hash = fileContentHash(toPath(path));
    } catch (const Error&) {
      stamp.hash = "unreadable";
    }
  }
  return stamp;
}

void DiskWatch::recheck() {
  std::vector<QString> changed;
  for (auto& [path, stamp] : known_) {
    if (QFileInfo::exists(path) && !watcher_.files().contains(path)) watcher_.addPath(path);  // replaced by a rename
    const Stamp now = stampOf(path);
    if (now == stamp) continue;
    stamp = now;  // reported once per change
    changed.push_back(path);
  }
  for (const QString& path : changed) emit fileChanged(path);
}

}  // namespace posemls::ui
