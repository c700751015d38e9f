#include "actions/onion_skin_actions.h"

#include <QAction>
#include <QActionGroup>
#include <QMenu>

#include "viewport/viewport.h"

namespace posemls::ui {

namespace {

/// A submenu of exclusive choices among `values`, following `changed` and calling `set`.
template <typename Changed, typename Set>
void addChoices(QMenu* menu, const QString& title, const char* name, std::initializer_list<int> values, int current,
                Viewport& viewport, Changed changed, Set set, QObject* owner) {
  QMenu* sub = menu->addMenu(title);
  auto* group = new QActionGroup(owner);
  for (int value : values) {
    QAction* action = group->addAction(QString::number(value));
    action->setObjectName(QStringLiteral("%1%2Action").arg(QLatin1String(name)).arg(value));
    action->setCheckable(true);
    action->setChecked(value == current);
    QObject::connect(action, &QAction::triggered, &viewport, [&viewport, set, value] { (viewport.*set)(value); });
  }
  sub->addActions(group->actions());
  QObject::connect(&viewport, changed, group, [group, name](int value) {
    for (QAction* action : group->actions()) {
      action->setChecked(action->objectName() == QStringLiteral("%1%2Action").arg(QLatin1String(name)).arg(value));
    }
  });
}

}  // namespace

void addOnionSkinActions(QMenu* menu, Viewport& viewport, QObject* owner) {
  auto* toggle = new QAction(QObject::tr("Onion S&kin"), owner);
  toggle->setObjectName(QStringLiteral("onionSkinAction"));
  toggle->setCheckable(true);
  toggle->setChecked(viewport.onionSkin());
  toggle->setStatusTip(QObject::tr("Show the posed mesh a few frames before (blue) and after (green) the current one"));
  QObject::connect(toggle, &QAction::toggled, &viewport, &Viewport::setOnionSkin);
  QObject::connect(&viewport, &Viewport::onionSkinChanged, toggle, &QAction::setChecked);
  menu->addAction(toggle);
  addChoices(menu, QObject::tr("Onion Skin &Frames"), "onionFrames", {1, 2, 3, 4}, viewport.onionFrames(), viewport,
             &Viewport::onionFramesChanged, &Viewport::setOnionFrames, owner);
  addChoices(menu, QObject::tr("Onion Skin S&tep"), "onionStep", {1, 2, 5, 10}, viewport.onionStep(), viewport,
             &Viewport::onionStepChanged, &Viewport::setOnionStep, owner);
}

}  // namespace posemls::ui
