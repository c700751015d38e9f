#pragma once
// Placing fit markers (core's rig/fit_markers.h) in the viewport, as the web auto-riggers
// ask for them: the status bar names the next marker ("Click the chin"), a click puts it in
// the middle of the limb under the cursor (the view ray's first passage through the mesh),
// Backspace takes the last one back, Space skips one, Enter fits with those placed, Esc
// gives up. While it runs the viewport hands it every click and key.

#include <QObject>
#include <vector>

#include "posemls/rig/fit_markers.h"
#include "tools/viewport_tool.h"

namespace posemls::ui {

class Document;
class Viewport;

class MarkerTool : public QObject, public ViewportTool {
  Q_OBJECT

 public:
  MarkerTool(Viewport& viewport, Document& document);

  /// Starts asking for `markers` in order (those of a template: markersFor()).
  void start(std::vector<MarkerMeaning> markers);
  bool active() const { return active_; }
  /// The markers placed so far.
  const FitMarkers& placed() const { return placed_; }
  /// Places the current marker at `pixel`, as a click does (false: no mesh there).
  bool placeAt(const Eigen::Vector2f& pixel);

  bool mousePress(QMouseEvent* event) override;
  bool mouseMove(QMouseEvent*) override { return active_; }
  bool mouseRelease(QMouseEvent*) override { return active_; }
  bool keyPress(QKeyEvent* event) override;
  void decorate(OverlayScene& scene, HandleHighlight& highlight) const override;
  bool busy() const override { return active_; }
  void cancel(bool restore = true) override;

 signals:
  /// Enter, or the last marker placed: fit with these.
  void finished(const posemls::FitMarkers& markers);
  /// Esc.
  void cancelled();

 private:
  void prompt();
  void finish();

  Viewport& viewport_;
  Document& document_;
  std::vector<MarkerMeaning> markers_;
  std::size_t next_ = 0;
  std::vector<std::string> order_;  ///< the names placed, in order (for Backspace)
  FitMarkers placed_;
  bool active_ = false;
};

}  // namespace posemls::ui
