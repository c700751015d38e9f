// Drawing the graph editor: the grid with frame and value labels, the curves (extended flat
// beyond their end keys), keys, the selected keys' handles, the current frame line.

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include "timeline/graph_editor_widget.h"

namespace posemls::ui {

namespace {

/// X red, Y green, Z blue (along/across: red/green), darker for rotation, lighter for scale.
QColor curveColor(const GraphCurve& curve) {
  static const QColor base[] = {QColor(230, 80, 80), QColor(110, 200, 90), QColor(90, 140, 240)};
  QColor c = base[std::clamp(curve.component, 0, 2)];
  if (curve.channel == Channel::Rotation) c = c.darker(115);
  if (curve.channel == Channel::Scale) c = c.lighter(125);
  return c;
}

QString numberLabel(double v, double step) {
  const int decimals = std::clamp(int(std::ceil(-std::log10(step))), 0, 6);
  return QString::number(v, 'f', decimals);
}

}  // namespace

void GraphEditorWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(42, 42, 46));
  p.setRenderHint(QPainter::Antialiasing, false);

  // Grid: frames across, values up, labelled along the bottom and the left.
  const double frameStep = std::max(1.0, GraphEditorView::gridStep(view_.framesPerPixel(), 60.0));
  const double valueStep = GraphEditorView::gridStep(view_.valuesPerPixel(), 36.0);
  p.setFont(font());
  const QColor gridColor(60, 60, 66), textColor(150, 150, 158);
  for (double f = std::ceil(view_.firstFrame() / frameStep) * frameStep; f <= view_.lastFrame(); f += frameStep) {
    const int x = int(std::lround(view_.xForFrame(f)));
    p.setPen(gridColor);
    p.drawLine(x, 0, x, height());
    p.setPen(textColor);
    p.drawText(x + 3, height() - 4, numberLabel(f, frameStep));
  }
  for (double v = std::ceil(view_.lowestValue() / valueStep) * valueStep; v <= view_.highestValue(); v += valueStep) {
    const int y = int(std::lround(view_.yForValue(v)));
    p.setPen(std::abs(v) < valueStep * 1e-6 ? QColor(85, 85, 92) : gridColor);
    p.drawLine(0, y, width(), y);
    p.setPen(textColor);
    p.drawText(3, y - 3, numberLabel(v, valueStep));
  }

  // Curves, flat before the first key and after the last (as sampling holds them).
  p.setRenderHint(QPainter::Antialiasing, true);
  for (const GraphCurve& curve : curves_) {
    if (curve.samples.empty()) continue;
    QPainterPath path(QPointF(0.0, view_.yForValue(curve.samples.front().y())));
    for (const Eigen::Vector2d& s : curve.samples) path.lineTo(view_.xForFrame(s.x()), view_.yForValue(s.y()));
    path.lineTo(width(), view_.yForValue(curve.samples.back().y()));
    p.setPen(QPen(curveColor(curve), 1.5));
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
  }

  // Keys, and the handles of selected keys.
  const QColor selectedColor(255, 200, 60);
  for (const GraphCurve& curve : curves_)
    for (const GraphKey& key : curve.keys) {
      const GraphPoint point{key.id, curve.component, 0};
      const bool selected = std::find(selection_.begin(), selection_.end(), point) != selection_.end();
      const QPointF at(view_.xForFrame(key.frame), view_.yForValue(key.value));
      if (selected) {
        for (int side : {-1, +1}) {
          const Eigen::Vector2d h = key.handlePoint(side);
          const QPointF hp(view_.xForFrame(h.x()), view_.yForValue(h.y()));
          const bool handleSelected = drag_ == Drag::Handle && pressed_ == GraphPoint{key.id, curve.component, side};
          p.setPen(QPen(QColor(200, 200, 200, 170), 1.0));
          p.drawLine(at, hp);
          p.setBrush(handleSelected ? selectedColor : QColor(220, 220, 220));
          p.setPen(Qt::black);
          p.drawEllipse(hp, 3.5, 3.5);
        }
      }
      p.setPen(Qt::black);
      p.setBrush(selected ? selectedColor : QColor(235, 235, 235));
      p.drawRect(QRectF(at.x() - 3.5, at.y() - 3.5, 7.0, 7.0));
    }

  // The current frame.
  p.setRenderHint(QPainter::Antialiasing, false);
  const int x = int(std::lround(view_.xForFrame(currentFrame_)));
  p.setPen(QPen(QColor(80, 150, 255), 2.0));
  p.drawLine(x, 0, x, height());

  // The curves' names, top right, in their colours.
  int y = 14;
  for (const GraphCurve& curve : curves_) {
    if (y > height() - 20) break;
    p.setPen(curveColor(curve));
    const QString label = QString::fromStdString(curve.label());
    p.drawText(width() - p.fontMetrics().horizontalAdvance(label) - 6, y, label);
    y += p.fontMetrics().height();
  }
  if (curves_.empty()) {
    p.setPen(textColor);
    p.drawText(rect(), Qt::AlignCenter, clip_ ? tr("No keys on the selected handles") : tr("No clip"));
  }
}

}  // namespace posemls::ui
