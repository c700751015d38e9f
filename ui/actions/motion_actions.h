#pragma once
// File > Import Motion...: a BVH capture or a glTF skin's animation onto the project's rig
// as a new clip (core's loadMotion, mapMotion, retargetMotion, plantFeet): the file chosen,
// for a glTF of several animations the one to use, the mapping shown for the user to
// change (MotionMappingDialog), the clip added as one undo step and made the active one.

#include <QObject>
#include <functional>

#include "common/error_reporter.h"

class QAction;
class QDialog;
class QWidget;

namespace posemls::ui {

class Document;

class MotionActions : public QObject {
  Q_OBJECT

 public:
  MotionActions(Document& document, QWidget* window, ErrorReporter report, QObject* parent = nullptr);

  QAction* importMotionAction() const { return import_; }
  /// Replaces the file dialog (tests): returns the chosen path, empty to cancel.
  using PathChooser = std::function<QString()>;
  void setPathChooser(PathChooser chooser) { chooser_ = std::move(chooser); }
  /// Replaces how the animation choice and the mapping dialog run (default: exec());
  /// returns its result.
  using DialogRunner = std::function<int(QDialog& dialog)>;
  void setDialogRunner(DialogRunner runner) { runner_ = std::move(runner); }

  /// Imports `path` (asking for the mapping); false when cancelled or refused.
  bool importMotion(const QString& path);

 private:
  Document& document_;
  QWidget* window_;
  ErrorReporter report_;
  QAction* import_;
  PathChooser chooser_;
  DialogRunner runner_;
};

}  // namespace posemls::ui
