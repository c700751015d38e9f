// Help > Keyboard Shortcuts lists every action's shortcut with where it lives.

#include <gtest/gtest.h>

#include <QAction>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>

#include "dialogs/shortcuts_dialog.h"

namespace posemls::ui {
namespace {

TEST(Shortcuts, ListsMenuActionsWidgetActionsAndExtras) {
  QMainWindow window;
  QMenu* file = window.menuBar()->addMenu("&File");
  file->addAction("&Open...")->setShortcut(QKeySequence::Open);
  QMenu* sub = file->addMenu("&Recent");
  sub->addAction("Clear")->setShortcut(QKeySequence("Ctrl+Shift+R"));
  file->addAction("No shortcut");
  auto* play = new QAction("Play", &window);
  play->setShortcut(QKeySequence(Qt::Key_Space));
  window.addAction(play);
  QAction grab("Grab (move)", nullptr);
  grab.setShortcut(QKeySequence(Qt::Key_G));

  ShortcutsDialog dialog(&window, {&grab});
  EXPECT_EQ(dialog.rowCount(), 4);
  EXPECT_TRUE(dialog.lists("Open", QKeySequence(QKeySequence::Open).toString()));
  EXPECT_TRUE(dialog.lists("Clear", "Ctrl+Shift+R"));
  EXPECT_TRUE(dialog.lists("Play", "Space"));
  EXPECT_TRUE(dialog.lists("Grab (move)", "G"));
  EXPECT_FALSE(dialog.lists("No shortcut", ""));
}

}  // namespace
}  // namespace posemls::ui
