#pragma once
// The Open Recent menu and its list: most recent first, at most kMax, no duplicates,
// kept in QSettings ("recentFiles") so a new session reads them back.

#include <QObject>
#include <QStringList>

class QMenu;

namespace posemls::ui {

class RecentFiles : public QObject {
  Q_OBJECT

 public:
  static constexpr int kMax = 10;

  /// Fills `menu` (owned by the caller) from the settings.
  RecentFiles(QMenu* menu, QObject* parent);

  QStringList files() const { return files_; }
  /// Puts `path` first (an empty path is ignored) and saves the list.
  void add(const QString& path);
  /// Drops `path` (as given or absolute) and saves the list.
  void remove(const QString& path);
  void clear();

 signals:
  /// A recent file was chosen from the menu.
  void openRequested(const QString& path);

 private:
  void rebuild();
  void save() const;

  QMenu* menu_;
  QStringList files_;
};

}  // namespace posemls::ui
