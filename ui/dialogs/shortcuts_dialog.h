#pragma once
// Help > Keyboard Shortcuts: every shortcut of the window's actions (menus, toolbars and
// the widgets' own), with the menu it lives in, in a filterable table.

#include <QDialog>
#include <QList>

class QAction;
class QLineEdit;
class QTableWidget;
class QWidget;

namespace posemls::ui {

class ShortcutsDialog : public QDialog {
  Q_OBJECT

 public:
  /// Lists the shortcuts of every action reachable from `window` (its menus and all its
  /// child widgets' actions) plus `extra` actions (e.g. viewport keys that are not
  /// QActions, given as actions with a shortcut and text).
  explicit ShortcutsDialog(QWidget* window, const QList<QAction*>& extra = {}, QWidget* parent = nullptr);

  /// Rows shown: (action, shortcut, where).
  int rowCount() const;
  /// Whether a row lists `text` (the action's text without '&') with `shortcut`.
  bool lists(const QString& text, const QString& shortcut) const;

 private:
  void filter(const QString& text);
  QTableWidget* table_;
  QLineEdit* search_;
};

}  // namespace posemls::ui
