#pragma once
// What the viewport hands its left button, keys and wheel to: the pose tool (select,
// gizmos, G/R/S) or the rig tool (joints, add bone, add point). Camera moves (middle
// button, Alt + left, the wheel over nothing) stay with the viewport.

#include <QString>

class QKeyEvent;
class QMouseEvent;
class QWheelEvent;

namespace posemls::ui {

struct OverlayScene;
struct HandleHighlight;

class ViewportTool {
 public:
  virtual ~ViewportTool() = default;
  /// Each returns true when it used the event.
  virtual bool mousePress(QMouseEvent* event) = 0;
  virtual bool mouseMove(QMouseEvent* event) = 0;
  virtual bool mouseRelease(QMouseEvent* event) = 0;
  virtual bool keyPress(QKeyEvent* event) = 0;
  virtual bool wheel(QWheelEvent*) { return false; }
  /// Adds what the tool draws (gizmos, previews) and sets the hovered handle.
  virtual void decorate(OverlayScene& scene, HandleHighlight& highlight) const = 0;
  /// True while a drag or modal transform runs (the viewport keeps the keys for it).
  virtual bool busy() const = 0;
  /// Abandons a running drag or modal transform, restoring what it changed (with `restore`
  /// false, leaving the document as it is: an undo changed it meanwhile).
  virtual void cancel(bool restore = true) = 0;
};

}  // namespace posemls::ui
