#pragma once
// The Rig menu: edit the rig (Tab), add bones and point handles in the viewport, delete
// the selected handles, mirror the selected chain to the other side, load a template from
// rigs/ and fit it to the mesh. Each change is one undo step through the document.

#include <QObject>
#include <QString>

#include "common/error_reporter.h"
#include "posemls/rig/fit_markers.h"

class QAction;
class QMenu;
class QToolBar;
class QWidget;

namespace posemls::ui {

class Document;
class RigTool;
class MarkerTool;

class RigActions : public QObject {
  Q_OBJECT

 public:
  RigActions(Document& document, RigTool& tool, MarkerTool& markers, QWidget* dialogParent, ErrorReporter report,
             QObject* parent);

  /// Fills the Rig menu and adds the building tools to `toolBar`.
  void populate(QMenu* menu, QToolBar* toolBar);
  QAction* deleteAction() const { return delete_; }
  /// Edit Rig (Tab): its shortcut works only in the widget it is added to (the viewport),
  /// so Tab still moves the focus in the docks.
  QAction* editAction() const { return edit_; }
  QAction* placeMarkersAction() const { return placeMarkers_; }

 public slots:
  /// Loads the rig template at `path` (rig JSON), fits it to the rest mesh and makes it the
  /// rig, as one undo step. Reports failures; true on success.
  bool loadTemplate(const QString& path);
  /// loadTemplate() honouring `markers` (placed with Place Markers).
  bool fitTemplate(const QString& path, const FitMarkers& markers);
  /// Rig > Place Markers: asks for the markers of the last template (choosing one first
  /// when none was loaded) in the viewport, then fits it with them.
  void placeMarkers();
  /// Deletes the selected handles (their children go to their parents).
  void deleteSelected();
  /// Mirrors the active handle and its descendants onto the other side.
  void mirrorChain();
  /// Makes handle `index` the child of `parent` (-1: a root), as one undo step.
  void reparent(int index, int parent);

 private slots:
  void chooseTemplate();
  void updateActions();

 private:
  Document& document_;
  RigTool& tool_;
  QWidget* dialogParent_;
  ErrorReporter report_;
  QAction* edit_ = nullptr;
  QAction* addBone_ = nullptr;
  QAction* addPoint_ = nullptr;
  QAction* delete_ = nullptr;
  QAction* mirror_ = nullptr;
  QAction* template_ = nullptr;
  QAction* placeMarkers_ = nullptr;
  MarkerTool& markerTool_;
  QString templatePath_;  ///< the template last fitted, for Place Markers
};

}  // namespace posemls::ui
