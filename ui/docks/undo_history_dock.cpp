#include "docks/undo_history_dock.h"

#include <QUndoView>

namespace posemls::ui {

UndoHistoryDock::UndoHistoryDock(QUndoStack* stack, QWidget* parent) : QDockWidget(tr("Undo History"), parent) {
  setObjectName(QStringLiteral("undoHistoryDock"));
  view_ = new QUndoView(stack, this);
  view_->setObjectName(QStringLiteral("undoHistoryView"));
  view_->setEmptyLabel(tr("<original>"));
  setWidget(view_);
}

}  // namespace posemls::ui
