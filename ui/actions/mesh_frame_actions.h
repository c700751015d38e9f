#pragma once
// View > Up Axis (Auto: from the character's structure; or an axis) and View > Flip
// Faces: the mesh file's frame (core's mesh_frame.h), each change one undo step; and the
// question a freshly opened inside-out mesh asks. The question can be replaced, so
// tests need no modal dialog.

#include <QObject>
#include <QString>
#include <array>
#include <functional>

#include "common/error_reporter.h"

class QAction;
class QActionGroup;
class QMenu;
class QWidget;

namespace posemls::ui {

class Document;

class MeshFrameActions : public QObject {
  Q_OBJECT

 public:
  /// Asks whether to flip an inside-out mesh; `text` names it. True flips.
  using FlipQuestion = std::function<bool(const QString& text)>;

  MeshFrameActions(Document& document, QWidget* dialogParent, ErrorReporter report, QObject* parent);

  /// Adds the Up Axis submenu and Flip Faces to `menu`.
  void addTo(QMenu* menu);
  void setFlipQuestion(FlipQuestion question) { question_ = std::move(question); }
  /// The action choosing up axis `index` in UpAxis order (objectName "upAxis+z", ...).
  QAction* upAxisAction(int index) const { return upAxis_[std::size_t(index)]; }
  /// Up Axis > Auto (objectName "upAxisAuto"): the axis the structure gives.
  QAction* autoUpAction() const { return auto_; }
  QAction* flipAction() const { return flip_; }

 public slots:
  /// Asks whether to flip the document's mesh when it is inside-out (after a mesh file opens).
  void offerFlip();

 private:
  void syncChecks();

  Document& document_;
  QWidget* dialogParent_;
  ErrorReporter report_;
  FlipQuestion question_;
  QActionGroup* group_ = nullptr;
  std::array<QAction*, 6> upAxis_{};
  QAction* flip_ = nullptr;
  QAction* auto_ = nullptr;
};

}  // namespace posemls::ui
