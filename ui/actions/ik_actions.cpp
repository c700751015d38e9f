#include "actions/ik_actions.h"

#include <QAction>
#include <QMenu>

#include "document/document.h"

namespace posemls::ui {

IkActions::IkActions(Document& document, ErrorReporter report, QObject* parent)
    : QObject(parent), document_(document), report_(std::move(report)) {
  addChain_ = new QAction(tr("Add &IK Chain"), this);
  addChain_->setObjectName("addIkChainAction");
  addChain_->setStatusTip(
      tr("A two-bone IK chain ending at the selected bone (foot, hand): drag its target "
         "(square) and pole (dot) in the view"));
  connect(addChain_, &QAction::triggered, this, &IkActions::addChain);
  bake_ = new QAction(tr("Ba&ke IK to FK Keys"), this);
  bake_->setObjectName("bakeIkAction");
  bake_->setStatusTip(tr("Key the chains' bones at every frame of the clip as IK poses them, and turn IK off"));
  connect(bake_, &QAction::triggered, this, &IkActions::bake);
  connect(&document_, &Document::selectionChanged, this, &IkActions::updateActions);
  connect(&document_, &Document::rigChanged, this, &IkActions::updateActions);
  connect(&document_, &Document::editingRigChanged, this, &IkActions::updateActions);
  updateActions();
}

void IkActions::populate(QMenu* menu) {
  menu->addSeparator();
  menu->addAction(addChain_);
  menu->addAction(bake_);
}

void IkActions::addChain() {
  runGuarded(report_, tr("Cannot add the IK chain"), [&] {
    const int end = document_.activeHandle();
    if (end >= 0) document_.addIkChain(end);
  });
}

void IkActions::bake() {
  runGuarded(report_, tr("Cannot bake the IK"), [&] { document_.bakeIkToFk(); });
}

void IkActions::updateActions() {
  const bool open = document_.project() != nullptr;
  addChain_->setEnabled(open && document_.activeHandle() >= 0);
  bake_->setEnabled(open && !document_.rig().ikChains.empty());
}

}  // namespace posemls::ui
