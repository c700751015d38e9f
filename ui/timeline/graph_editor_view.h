#pragma once
// The graph editor's view, without a window: frames across, values up, the visible range,
// framing (all, selected), zoom and pan, and which key or handle is under the pointer.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "timeline/graph_editor_curves.h"

namespace posemls::ui {

class GraphEditorView {
 public:
  /// Pixels kept free around what frame() fits.
  static constexpr double kMargin = 28.0;

  /// The widget's size in pixels.
  void setSize(double width, double height);
  double width() const { return width_; }
  double height() const { return height_; }

  double xForFrame(double frame) const;
  double frameForX(double x) const;
  double yForValue(double value) const;
  double valueForY(double y) const;
  /// Frames and values per pixel.
  double framesPerPixel() const { return (frame1_ - frame0_) / width_; }
  double valuesPerPixel() const { return (value1_ - value0_) / height_; }
  /// The visible ranges.
  double firstFrame() const { return frame0_; }
  double lastFrame() const { return frame1_; }
  double lowestValue() const { return value0_; }
  double highestValue() const { return value1_; }

  /// Shows the box (lo, hi) = ((frame, value), (frame, value)) inside the margins; a box
  /// flat in a direction gets a little height (or width) around it.
  void frame(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
  /// Frames all of `curves`, or only `selected` when it is non-empty and names something;
  /// returns false (view unchanged) when there is nothing to frame.
  bool frameCurves(const std::vector<GraphCurve>& curves, const std::vector<GraphPoint>& selected = {});
  /// Zooms by `factor` (> 1 zooms in) about the pixel (x, y), along the frames and/or values.
  void zoom(double factor, double x, double y, bool frames = true, bool values = true);
  /// Moves the view by (dx, dy) pixels (the content follows the pointer).
  void pan(double dx, double dy);

  /// The key or handle drawn nearest to pixel (x, y) within `radius` pixels: handles are
  /// drawn (and found) only for keys in `showHandles` (points with side 0); a handle wins
  /// over a key at the same distance. nullopt when nothing is that near.
  std::optional<GraphPoint> pointAt(const std::vector<GraphCurve>& curves, const std::vector<GraphPoint>& showHandles, double x,
                                    double y, double radius) const;
  /// The pixel of `point` (a key or a handle), if `curves` has it.
  std::optional<Eigen::Vector2d> pixelOf(const std::vector<GraphCurve>& curves, const GraphPoint& point) const;

  /// A round step (1, 2 or 5 times a power of ten) at least `pixels` apart on screen.
  static double gridStep(double unitsPerPixel, double pixels);

 private:
  double width_ = 400.0, height_ = 200.0;
  double frame0_ = -5.0, frame1_ = 65.0;
  double value0_ = -1.5, value1_ = 1.5;
};

}  // namespace posemls::ui
