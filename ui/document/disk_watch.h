#pragma once
// Notices when another program changes the open project or its mesh on disk: the files
// (and their folders, since an atomic save replaces the file) are watched, and a change is
// one when the file's size, time or, for a project, content differs from what this
// window last read or wrote. The window then asks whether to reload or keep its version,
// and a save asks before overwriting a change it has not shown yet.

#include <QDateTime>
#include <QFileSystemWatcher>
#include <QObject>
#include <QString>
#include <map>
#include <string>

namespace posemls::ui {

class DiskWatch : public QObject {
  Q_OBJECT

 public:
  explicit DiskWatch(QObject* parent = nullptr);

  /// Watches `project` and `mesh` (either may be empty) as they are now: what this window
  /// has read or just written. Replaces what was watched before.
  void track(const QString& project, const QString& mesh);
  /// Takes the file as it is now as known (the user chose to keep their version, or reloaded it).
  void acknowledge(const QString& path);
  /// True when `path` (a tracked file) differs on disk from what was tracked or acknowledged.
  bool changedOnDisk(const QString& path) const;

 signals:
  /// Another program changed (or removed) a tracked file; reported once per change.
  void fileChanged(const QString& path);

 private:
  struct Stamp {
    bool exists = false;
    qint64 size = -1;
    QDateTime modified;
    std::string hash;  ///< content hash, for the project only (small; a mesh is compared by size and time)
    bool operator==(const Stamp& o) const {
      return exists == o.exists && size == o.size && modified == o.modified && hash == o.hash;
    }
  };
  Stamp stampOf(const QString& path) const;
  void recheck();

  QFileSystemWatcher watcher_;
  QString project_;
  std::map<QString, Stamp> known_;
};

}  // namespace posemls::ui
