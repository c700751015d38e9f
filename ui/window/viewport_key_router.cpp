#include "window/viewport_key_router.h"

#include <QAbstractItemView>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QCursor>
#include <QKeyEvent>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QTextEdit>

#include "viewport/viewport.h"

namespace posemls::ui {

namespace {

bool isNavigationKey(int key) {
  switch (key) {
    case Qt::Key_Up:
    case Qt::Key_Down:
    case Qt::Key_Left:
    case Qt::Key_Right:
    case Qt::Key_Home:
    case Qt::Key_End:
    case Qt::Key_PageUp:
    case Qt::Key_PageDown:
    case Qt::Key_Return:
    case Qt::Key_Enter:
    case Qt::Key_F2: return true;
    default: return false;
  }
}

// A focused widget that the arrows and Home/End move through: a dock's combo box keeps
// them even with the pointer resting over the viewport (Up there is "next key" otherwise).
bool takesNavigationKeys(const QWidget* widget) {
  return qobject_cast<const QComboBox*>(widget) || qobject_cast<const QAbstractSlider*>(widget) ||
         qobject_cast<const QAbstractItemView*>(widget);
}

}  // namespace

ViewportKeyRouter::ViewportKeyRouter(Viewport& viewport, QWidget& outliner, QObject* parent)
    : QObject(parent), viewport_(viewport), outliner_(outliner) {
  qApp->installEventFilter(this);
}

ViewportKeyRouter::~ViewportKeyRouter() { qApp->removeEventFilter(this); }

bool ViewportKeyRouter::isTextEntry(const QWidget* widget) {
  return qobject_cast<const QLineEdit*>(widget) || qobject_cast<const QAbstractSpinBox*>(widget) ||
         qobject_cast<const QTextEdit*>(widget) || qobject_cast<const QPlainTextEdit*>(widget);
}

bool ViewportKeyRouter::pointerOverViewport() const {
  return viewport_.isVisible() && (viewport_.underMouse() || viewport_.rect().contains(viewport_.mapFromGlobal(QCursor::pos())));
}

bool ViewportKeyRouter::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::KeyPress) return false;
  auto* target = qobject_cast<QWidget*>(watched);
  // Only the widget a key press is aimed at (the filter sees it again as it propagates).
  if (!target || target != QApplication::focusWidget() || target->window() != viewport_.window()) return false;
  if (target == &viewport_ || viewport_.isAncestorOf(target) || isTextEntry(target)) return false;
  auto* key = static_cast<QKeyEvent*>(event);
  const bool fromOutliner = outliner_.isAncestorOf(target);
  if ((fromOutliner || takesNavigationKeys(target)) && isNavigationKey(key->key())) return false;
  if (!fromOutliner && !pointerOverViewport()) return false;
  return viewport_.takeKey(key);
}

}  // namespace posemls::ui
