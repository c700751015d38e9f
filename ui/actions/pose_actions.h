#pragma once
// The Pose menu and the posing part of the toolbar: reset selected / all, copy, paste,
// paste flipped, mirror; auto keying; the gizmo (move, rotate, scale) and its space
// (local, parent). Each pose change is one undo step through the document.

#include <QObject>
#include <optional>

#include "common/error_reporter.h"
#include "posemls/rig/pose_ops.h"

class QAction;
class QActionGroup;
class QMenu;
class QToolBar;

namespace posemls::ui {

class Document;
class PoseTool;

class PoseActions : public QObject {
  Q_OBJECT

 public:
  PoseActions(Document& document, PoseTool& tool, ErrorReporter report, QObject* parent);

  /// Fills the Pose menu and adds the gizmo choices to `toolBar`.
  void populate(QMenu* menu, QToolBar* toolBar);

  /// Whether a copied pose is waiting to be pasted.
  bool hasClipboard() const { return !clipboard_.empty(); }

 public slots:
  void resetSelected();
  void resetAll();
  void copy();
  void paste();
  void pasteFlipped();
  void mirror();

 private:
  std::vector<std::string> selectedNames() const;
  void updateEnabled();

  Document& document_;
  PoseTool& tool_;
  ErrorReporter report_;
  PoseClipboard clipboard_;
  QAction* resetSelected_ = nullptr;
  QAction* resetAll_ = nullptr;
  QAction* copy_ = nullptr;
  QAction* paste_ = nullptr;
  QAction* pasteFlipped_ = nullptr;
  QAction* mirror_ = nullptr;
  QAction* autoKey_ = nullptr;
  QActionGroup* gizmoGroup_ = nullptr;
  QActionGroup* spaceGroup_ = nullptr;
};

}  // namespace posemls::ui
