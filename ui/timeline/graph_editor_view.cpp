#include "timeline/graph_editor_view.h"

#include <algorithm>
#include <cmath>

namespace posemls::ui {

void GraphEditorView::setSize(double width, double height) {
  width_ = std::max(width, 2.0 * kMargin + 1.0);
  height_ = std::max(height, 2.0 * kMargin + 1.0);
}

double GraphEditorView::xForFrame(double frame) const { return (frame - frame0_) / (frame1_ - frame0_) * width_; }
double GraphEditorView::frameForX(double x) const { return frame0_ + x / width_ * (frame1_ - frame0_); }
double GraphEditorView::yForValue(double value) const { return (value1_ - value) / (value1_ - value0_) * height_; }
double GraphEditorView::valueForY(double y) const { return value1_ - y / height_ * (value1_ - value0_); }

void GraphEditorView::frame(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  double f0 = lo.x(), f1 = hi.x(), v0 = lo.y(), v1 = hi.y();
  if (!(f1 - f0 > 1e-6)) {
    f0 -= 5.0;
    f1 += 5.0;
  }
  if (!(v1 - v0 > 1e-6)) {
    const double pad = std::max(1.0, std::abs(v0) * 0.1);
    v0 -= pad;
    v1 += pad;
  }
  // The box fills the widget less the margins on both sides.
  const double fx = (f1 - f0) / (width_ - 2.0 * kMargin);
  const double fy = (v1 - v0) / (height_ - 2.0 * kMargin);
  frame0_ = f0 - kMargin * fx;
  frame1_ = f1 + kMargin * fx;
  value0_ = v0 - kMargin * fy;
  value1_ = v1 + kMargin * fy;
}

bool GraphEditorView::frameCurves(const std::vector<GraphCurve>& curves, const std::vector<GraphPoint>& selected) {
  auto box = selected.empty() ? std::nullopt : graphBounds(curves, selected);
  if (!box) box = graphBounds(curves);
  if (!box) return false;
  frame(box->first, box->second);
  return true;
}

void GraphEditorView::zoom(double factor, double x, double y, bool frames, bool values) {
  if (!(factor > 0.0)) return;
  if (frames) {
    const double at = frameForX(x);
    frame0_ = at + (frame0_ - at) / factor;
    frame1_ = at + (frame1_ - at) / factor;
  }
  if (values) {
    const double at = valueForY(y);
    value0_ = at + (value0_ - at) / factor;
    value1_ = at + (value1_ - at) / factor;
  }
}

void GraphEditorView::pan(double dx, double dy) {
  const double df = -dx * framesPerPixel();
  const double dv = dy * valuesPerPixel();
  frame0_ += df;
  frame1_ += df;
  value0_ += dv;
  value1_ += dv;
}

std::optional<Eigen::Vector2d> GraphEditorView::pixelOf(const std::vector<GraphCurve>& curves, const GraphPoint& point) const {
  const auto where = findGraphKey(curves, point);
  if (!where) return std::nullopt;
  const GraphKey& key = curves[where->first].keys[where->second];
  const Eigen::Vector2d p = point.side == 0 ? Eigen::Vector2d(key.frame, key.value) : key.handlePoint(point.side);
  return Eigen::Vector2d(xForFrame(p.x()), yForValue(p.y()));
}

std::optional<GraphPoint> GraphEditorView::pointAt(const std::vector<GraphCurve>& curves,
                                                   const std::vector<GraphPoint>& showHandles, double x, double y,
                                                   double radius) const {
  std::optional<GraphPoint> best;
  double bestDistance = radius;
  const auto consider = [&](const GraphPoint& point, const Eigen::Vector2d& at, bool preferred) {
    const double d = std::hypot(xForFrame(at.x()) - x, yForValue(at.y()) - y);
    if (d < bestDistance || (preferred && d <= bestDistance)) {
      bestDistance = d;
      best = point;
    }
  };
  for (const GraphCurve& curve : curves)
    for (const GraphKey& key : curve.keys) {
      const GraphPoint point{key.id, curve.component, 0};
      consider(point, Eigen::Vector2d(key.frame, key.value), false);
      if (std::find(showHandles.begin(), showHandles.end(), point) == showHandles.end()) continue;
      for (int side : {-1, +1}) consider({key.id, curve.component, side}, key.handlePoint(side), true);
    }
  return best;
}

double GraphEditorView::gridStep(double unitsPerPixel, double pixels) {
  const double raw = std::abs(unitsPerPixel) * pixels;
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) return m * power;
  return 10.0 * power;
}

}  // namespace posemls::ui
