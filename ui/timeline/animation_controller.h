#pragma once
// The animation side of the main window, over the document: the timeline dock and the
// graph editor on the active clip (scrub, keys, playback at the clip's fps with the
// achieved fps in the status bar), insert key and auto key, and Help > Keyboard
// Shortcuts. It owns no scene state: every clip edit goes through the Document
// (DocumentClipEditor). Export is ExportActions', autosave and recovery SessionRecovery's.

#include <QList>
#include <QObject>
#include <QPointer>
#include <QStringList>
#include <memory>

#include "common/error_reporter.h"

class QAction;
class QLabel;
class QMainWindow;
class QMenu;

namespace posemls::ui {

class Document;
class DocumentClipEditor;
class GraphEditorDock;
class TimelineDock;

class AnimationController : public QObject {
  Q_OBJECT

 public:
  /// Adds the timeline dock and the graph editor to `window`, their actions to a Playback
  /// menu before Help, the shortcuts to the Help menu (found by title), and a status-bar
  /// label for the playback fps.
  AnimationController(QMainWindow& window, Document& document, ErrorReporter reportError);
  ~AnimationController() override;

  TimelineDock* timelineDock() const;
  /// The graph editor (View > Graph Editor), editing the same clip as the timeline.
  GraphEditorDock* graphEditorDock() const;
  QAction* shortcutsAction() const { return shortcutsAction_; }

 public slots:
  void showShortcuts();

 private:
  void createActions(QMainWindow& window);
  void connectDocument();
  void updateClip();
  void updateHandleFilter();
  /// The selected handles' names (the timeline's filter, what I keys).
  QStringList selectedHandleNames() const;

  QMainWindow& window_;
  Document& document_;
  ErrorReporter reportError_;
  std::unique_ptr<DocumentClipEditor> clipEditor_;
  QPointer<TimelineDock> dock_;
  QPointer<GraphEditorDock> graphDock_;
  QLabel* fpsLabel_ = nullptr;
  QAction* shortcutsAction_ = nullptr;
  QList<QAction*> viewportKeys_;  // listed in the shortcuts window (the viewport handles the keys)
};

}  // namespace posemls::ui
