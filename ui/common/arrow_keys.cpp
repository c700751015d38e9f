#include "common/arrow_keys.h"

#include <QEvent>
#include <QKeyEvent>
#include <QWidget>

namespace posemls::ui {

namespace {

class ArrowKeys : public QObject {
 public:
  using QObject::QObject;
  bool eventFilter(QObject*, QEvent* event) override {
    if (event->type() != QEvent::ShortcutOverride) return false;
    switch (static_cast<QKeyEvent*>(event)->key()) {
      case Qt::Key_Up:
      case Qt::Key_Down:
      case Qt::Key_Home:
      case Qt::Key_End:
      case Qt::Key_PageUp:
      case Qt::Key_PageDown:
        if (static_cast<QKeyEvent*>(event)->modifiers() == Qt::NoModifier) event->accept();  // the box's, not a shortcut
        return false;
      default: return false;
    }
  }
};

}  // namespace

void keepArrowKeys(QWidget* widget) { widget->installEventFilter(new ArrowKeys(widget)); }

}  // namespace posemls::ui
