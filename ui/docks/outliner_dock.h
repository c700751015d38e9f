#pragma once
// The Outliner dock: the rig's handles as a tree of parents and children. Selecting items
// selects handles (and follows the viewport's selection); F2 or a double click renames;
// dragging an item onto another makes it that handle's child (onto the empty area: a
// root); Delete deletes (the window's action).

#include <QDockWidget>
#include <QTreeWidget>
#include <functional>

#include "common/error_reporter.h"

namespace posemls::ui {

class Document;

/// The tree inside the dock: drops become reparent requests instead of moving items.
class OutlinerTree : public QTreeWidget {
  Q_OBJECT

 public:
  explicit OutlinerTree(QWidget* parent = nullptr);
  /// The handle an item stands for.
  static int handleOf(const QTreeWidgetItem* item);
  /// The item of handle `index`, or nullptr.
  QTreeWidgetItem* itemOf(int index) const;

 signals:
  /// An item was dropped: handle `index` should become the child of `parent` (-1: a root).
  void reparentRequested(int index, int parent);

 protected:
  void dropEvent(QDropEvent* event) override;
};

class OutlinerDock : public QDockWidget {
  Q_OBJECT

 public:
  /// `reparent` performs a reparent request (RigActions::reparent); failures go to `report`.
  OutlinerDock(Document& document, std::function<void(int, int)> reparent, ErrorReporter report, QWidget* parent = nullptr);

  OutlinerTree* tree() const { return tree_; }

 private slots:
  void rebuild();
  void showSelection();
  void takeSelection();
  void renameItem(QTreeWidgetItem* item, int column);

 private:
  Document& document_;
  OutlinerTree* tree_;
  std::function<void(int, int)> reparent_;
  ErrorReporter report_;
  bool updating_ = false;
};

}  // namespace posemls::ui
