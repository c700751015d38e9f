#pragma once
// The Rig menu's IK entries: Add IK Chain (on the selected end bone: it, its parent and
// its grandparent) and Bake IK to FK Keys (the active clip). Each is one undo step.

#include <QObject>

#include "common/error_reporter.h"

class QAction;
class QMenu;

namespace posemls::ui {

class Document;

class IkActions : public QObject {
  Q_OBJECT

 public:
  IkActions(Document& document, ErrorReporter report, QObject* parent);

  /// Appends the entries (after a separator) to `menu`.
  void populate(QMenu* menu);

 public slots:
  void addChain();
  void bake();

 private slots:
  void updateActions();

 private:
  Document& document_;
  ErrorReporter report_;
  QAction* addChain_ = nullptr;
  QAction* bake_ = nullptr;
};

}  // namespace posemls::ui
