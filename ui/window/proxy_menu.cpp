#include "window/proxy_menu.h"

#include <QAction>
#include <QActionGroup>
#include <QLocale>
#include <QMenu>
#include <QSettings>

#include "document/display_proxy.h"
#include "document/display_state.h"
#include "document/document.h"

namespace posemls::ui {

namespace {
constexpr const char* kSettingKey = "view/displayProxyVertices";
}

void addDisplayProxyMenu(QMenu* view, Document& document) {
  QMenu* menu = view->addMenu(QObject::tr("Display &Proxy While Interacting"));
  menu->setObjectName("displayProxyMenu");
  auto* group = new QActionGroup(menu);
  const int remembered = QSettings().value(kSettingKey, -1).toInt();
  const QLocale locale(QLocale::English);
  const QString automatic = QObject::tr("&Automatic (%1 vertices for meshes above %2)")
                                .arg(locale.toString(DisplayProxy::autoTargetVertices()), locale.toString(DisplayProxy::autoAboveVertices()));
  const struct {
    QString text;
    int vertices;
  } choices[] = {{automatic, -1},
                 {QObject::tr("&Off: always the full mesh"), 0},
                 {QObject::tr("10,000 vertices"), 10000},
                 {QObject::tr("30,000 vertices"), 30000},
                 {QObject::tr("60,000 vertices"), 60000},
                 {QObject::tr("120,000 vertices"), 120000},
                 {QObject::tr("250,000 vertices"), 250000}};
  for (const auto& choice : choices) {
    QAction* action = menu->addAction(choice.text);
    action->setCheckable(true);
    action->setChecked(choice.vertices == remembered);
    action->setData(choice.vertices);
    group->addAction(action);
    QObject::connect(action, &QAction::triggered, &document, [&document, vertices = choice.vertices] {
      QSettings().setValue(kSettingKey, vertices);
      document.display().setProxySetting(vertices);
    });
  }
  if (!group->checkedAction()) group->actions().front()->setChecked(true);
  document.display().setProxySetting(group->checkedAction()->data().toInt());
}

}  // namespace posemls::ui
