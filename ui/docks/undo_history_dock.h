#pragma once
// Edit > Undo History: the document's undo steps as a list (QUndoView); clicking a row
// undoes or redoes to just after that step, "<empty>" to before the first.

#include <QDockWidget>

class QUndoStack;
class QUndoView;

namespace posemls::ui {

class UndoHistoryDock : public QDockWidget {
  Q_OBJECT

 public:
  /// Shows `stack` (not owned; it must outlive the dock).
  explicit UndoHistoryDock(QUndoStack* stack, QWidget* parent = nullptr);

  QUndoView* view() const { return view_; }

 private:
  QUndoView* view_ = nullptr;
};

}  // namespace posemls::ui
