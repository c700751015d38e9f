#pragma once
// Finding a menu of the window's menu bar by its title, for the parts that add their
// actions to a menu the window made (Edit, View).

#include <QAction>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QString>

namespace posemls::ui {

/// The menu of the window's menu bar titled `title` (ignoring '&'), or nullptr.
inline QMenu* menuTitled(QMainWindow& window, const QString& title) {
  for (QAction* action : window.menuBar()->actions())
    if (action->menu() && action->text().remove(QLatin1Char('&')) == title) return action->menu();
  return nullptr;
}

}  // namespace posemls::ui
