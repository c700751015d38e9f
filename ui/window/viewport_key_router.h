#pragma once
// Sends the viewport's keys (G, R, S, Tab, the playback keys...) to the viewport when the
// keyboard focus is elsewhere but the user clearly means the view: the pointer is over it,
// or the focus is in the Outliner (a handle was just picked there). Text fields (line
// edits, spin boxes, text editors) always keep their keys, and the Outliner keeps its
// navigation keys (arrows, Home, End, Page Up/Down, Enter, F2).

#include <QObject>

class QKeyEvent;
class QWidget;

namespace posemls::ui {

class Viewport;

class ViewportKeyRouter : public QObject {
  Q_OBJECT

 public:
  /// Watches the application's key presses aimed at `viewport`'s window; `outliner` is
  /// the dock whose focus counts as "picked from the Outliner".
  ViewportKeyRouter(Viewport& viewport, QWidget& outliner, QObject* parent = nullptr);
  ~ViewportKeyRouter() override;

  /// Whether `widget` types text (its keys are never taken).
  static bool isTextEntry(const QWidget* widget);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  bool pointerOverViewport() const;

  Viewport& viewport_;
  QWidget& outliner_;
};

}  // namespace posemls::ui
