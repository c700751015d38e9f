#include "window/antialiasing_menu.h"

#include <QAction>
#include <QActionGroup>
#include <QMenu>

#include "viewport/gl_capabilities.h"

namespace posemls::ui {

void addAntialiasingMenu(QMenu* view) {
  QMenu* menu = view->addMenu(QObject::tr("&Antialiasing (at the next start)"));
  menu->setObjectName("antialiasingMenu");
  auto* group = new QActionGroup(menu);
  const Antialiasing remembered = rememberedAntialiasing();
  const struct {
    const char* text;
    Antialiasing setting;
  } choices[] = {{"&Automatic (off on software OpenGL)", Antialiasing::Automatic},
                 {"O&n: 4x multisampling", Antialiasing::On},
                 {"O&ff", Antialiasing::Off}};
  for (const auto& choice : choices) {
    QAction* action = menu->addAction(QObject::tr(choice.text));
    action->setCheckable(true);
    action->setChecked(choice.setting == remembered);
    action->setStatusTip(QObject::tr("Multisampling of the view; takes effect when PoseMLS starts again"));
    group->addAction(action);
    QObject::connect(action, &QAction::triggered, menu, [setting = choice.setting] { rememberAntialiasing(setting); });
  }
}

}  // namespace posemls::ui
