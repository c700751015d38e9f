#include "dialogs/shortcuts_dialog.h"

#include <QAction>
#include <QHeaderView>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QSet>
#include <QTableWidget>
#include <QVBoxLayout>

namespace posemls::ui {

namespace {

struct Entry {
  QString text, shortcut, where;
};

QString plain(QString text) { return text.remove(QLatin1Char('&')).remove(QStringLiteral("...")); }

/// Menu actions first (with their menu path), then any other action of the window's widgets.
void collect(QMenu* menu, const QString& path, QList<Entry>& out, QSet<QAction*>& seen) {
  for (QAction* action : menu->actions()) {
    if (action->menu()) {
      collect(action->menu(), path + QStringLiteral(" > ") + plain(action->text()), out, seen);
      continue;
    }
    seen.insert(action);
    for (const QKeySequence& key : action->shortcuts())
      out.push_back({plain(action->text()), key.toString(QKeySequence::NativeText), path});
  }
}

}  // namespace

ShortcutsDialog::ShortcutsDialog(QWidget* window, const QList<QAction*>& extra, QWidget* parent)
    : QDialog(parent), table_(new QTableWidget(this)), search_(new QLineEdit(this)) {
  setObjectName(QStringLiteral("shortcutsDialog"));
  setWindowTitle(tr("Keyboard Shortcuts"));
  QList<Entry> entries;
  QSet<QAction*> seen;
  if (auto* bar = window->findChild<QMenuBar*>()) {
    for (QAction* top : bar->actions())
      if (top->menu()) collect(top->menu(), plain(top->text()), entries, seen);
  }
  QList<QAction*> others = window->findChildren<QAction*>();
  others += extra;
  for (QAction* action : others) {
    if (seen.contains(action) || action->menu()) continue;
    seen.insert(action);
    for (const QKeySequence& key : action->shortcuts())
      entries.push_back({plain(action->text()), key.toString(QKeySequence::NativeText), tr("Window")});
  }

  table_->setColumnCount(3);
  table_->setHorizontalHeaderLabels({tr("Action"), tr("Shortcut"), tr("Where")});
  table_->setRowCount(int(entries.size()));
  for (int row = 0; row < entries.size(); ++row) {
    table_->setItem(row, 0, new QTableWidgetItem(entries[row].text));
    table_->setItem(row, 1, new QTableWidgetItem(entries[row].shortcut));
    table_->setItem(row, 2, new QTableWidgetItem(entries[row].where));
  }
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->resizeColumnsToContents();
  table_->verticalHeader()->hide();
  search_->setPlaceholderText(tr("Filter"));
  search_->setClearButtonEnabled(true);
  connect(search_, &QLineEdit::textChanged, this, &ShortcutsDialog::filter);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(search_);
  layout->addWidget(table_);
  resize(560, 520);
}

int ShortcutsDialog::rowCount() const { return table_->rowCount(); }

bool ShortcutsDialog::lists(const QString& text, const QString& shortcut) const {
  for (int row = 0; row < table_->rowCount(); ++row)
    if (table_->item(row, 0)->text() == text &&
        QKeySequence(table_->item(row, 1)->text(), QKeySequence::NativeText) == QKeySequence(shortcut))
      return true;
  return false;
}

void ShortcutsDialog::filter(const QString& text) {
  for (int row = 0; row < table_->rowCount(); ++row) {
    bool match = text.isEmpty();
    for (int column = 0; column < 3 && !match; ++column)
      match = table_->item(row, column)->text().contains(text, Qt::CaseInsensitive);
    table_->setRowHidden(row, !match);
  }
}

}  // namespace posemls::ui
