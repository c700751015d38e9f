#include "docks/outliner_dock.h"

#include <QDropEvent>
#include <QHeaderView>

#include "document/document.h"

namespace posemls::ui {

OutlinerTree::OutlinerTree(QWidget* parent) : QTreeWidget(parent) {
  setObjectName("outlinerTree");
  setHeaderHidden(true);
  setColumnCount(1);
  setSelectionMode(QAbstractItemView::ExtendedSelection);
  setDragDropMode(QAbstractItemView::InternalMove);
  setDefaultDropAction(Qt::MoveAction);
  setEditTriggers(QAbstractItemView::EditKeyPressed | QAbstractItemView::DoubleClicked);
}

int OutlinerTree::handleOf(const QTreeWidgetItem* item) { return item ? item->data(0, Qt::UserRole).toInt() : -1; }

QTreeWidgetItem* OutlinerTree::itemOf(int index) const {
  for (QTreeWidgetItemIterator it(const_cast<OutlinerTree*>(this)); *it; ++it) {
    if (handleOf(*it) == index) return *it;
  }
  return nullptr;
}

void OutlinerTree::dropEvent(QDropEvent* event) {
  const int dragged = handleOf(currentItem());
  QTreeWidgetItem* target = itemAt(event->position().toPoint());
  int parent = -1;
  if (target) {
    switch (dropIndicatorPosition()) {
      case QAbstractItemView::OnItem: parent = handleOf(target); break;
      case QAbstractItemView::AboveItem:
      case QAbstractItemView::BelowItem: parent = handleOf(target->parent()); break;
      case QAbstractItemView::OnViewport: parent = -1; break;
    }
  }
  // Not a move: the tree is rebuilt from the rig, so Qt must not remove the dragged rows.
  event->setDropAction(Qt::CopyAction);
  event->accept();
  if (dragged >= 0 && dragged != parent) {
    QMetaObject::invokeMethod(
        this, [this, dragged, parent] { emit reparentRequested(dragged, parent); }, Qt::QueuedConnection);
  }
}

OutlinerDock::OutlinerDock(Document& document, std::function<void(int, int)> reparent, ErrorReporter report, QWidget* parent)
    : QDockWidget(tr("Outliner"), parent),
      document_(document),
      tree_(new OutlinerTree(this)),
      reparent_(std::move(reparent)),
      report_(std::move(report)) {
  setObjectName("outlinerDock");
  setWidget(tree_);
  connect(&document_, &Document::rigChanged, this, &OutlinerDock::rebuild);
  connect(&document_, &Document::selectionChanged, this, &OutlinerDock::showSelection);
  connect(tree_, &QTreeWidget::itemSelectionChanged, this, &OutlinerDock::takeSelection);
  connect(tree_, &QTreeWidget::itemChanged, this, &OutlinerDock::renameItem);
  connect(tree_, &OutlinerTree::reparentRequested, this, [this](int index, int parent) {
    if (reparent_) reparent_(index, parent);
  });
  rebuild();
}

void OutlinerDock::rebuild() {
  updating_ = true;
  const QSignalBlocker block(tree_);
  tree_->clear();
  const Rig& rig = document_.rig();
  std::vector<QTreeWidgetItem*> items(rig.handles.size(), nullptr);
  for (int i : parentFirstOrder(rig)) {
    const RigHandle& h = rig.handles[std::size_t(i)];
    auto* item = h.parent >= 0 ? new QTreeWidgetItem(items[std::size_t(h.parent)]) : new QTreeWidgetItem(tree_);
    item->setText(0, QString::fromStdString(h.name));
    item->setData(0, Qt::UserRole, i);
    item->setToolTip(0, h.type == HandleType::Point ? tr("point handle") : tr("bone (ellipsoid handle)"));
    item->setFlags(item->flags() | Qt::ItemIsEditable | Qt::ItemIsDragEnabled | Qt::ItemIsDropEnabled);
    items[std::size_t(i)] = item;
  }
  tree_->expandAll();
  updating_ = false;
  showSelection();
}

void OutlinerDock::showSelection() {
  updating_ = true;
  {
    const QSignalBlocker block(tree_);
    tree_->clearSelection();
    for (int h : document_.selection()) {
      if (QTreeWidgetItem* item = tree_->itemOf(h)) item->setSelected(true);
    }
    if (QTreeWidgetItem* active = tree_->itemOf(document_.activeHandle())) {
      tree_->setCurrentItem(active, 0, QItemSelectionModel::NoUpdate);
      tree_->scrollToItem(active);
    }
  }
  tree_->viewport()->update();
  updating_ = false;
}

void OutlinerDock::takeSelection() {
  if (updating_) return;
  std::vector<int> selection;
  const int current = OutlinerTree::handleOf(tree_->currentItem());
  for (QTreeWidgetItem* item : tree_->selectedItems()) {
    if (OutlinerTree::handleOf(item) != current) selection.push_back(OutlinerTree::handleOf(item));
  }
  if (tree_->currentItem() && tree_->currentItem()->isSelected()) selection.push_back(current);
  document_.setSelection(selection);
}

void OutlinerDock::renameItem(QTreeWidgetItem* item, int) {
  if (updating_) return;
  const int index = OutlinerTree::handleOf(item);
  if (index < 0 || index >= int(document_.rig().handles.size())) return;
  const QString name = item->text(0);
  if (name.toStdString() == document_.rig().handles[std::size_t(index)].name) return;
  // Queued: renaming rebuilds the tree, which must not happen inside the editor's commit.
  QMetaObject::invokeMethod(
      this,
      [this, index, name] {
        if (!runGuarded(report_, tr("Cannot rename the handle"), [&] { document_.renameHandle(index, name); })) {
          rebuild();  // back to the old name
        }
      },
      Qt::QueuedConnection);
}

}  // namespace posemls::ui
