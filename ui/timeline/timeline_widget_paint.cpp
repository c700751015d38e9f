// TimelineWidget's painting: the frame ruler with the playback range, the rows of key
// diamonds (selected ones highlighted), the current-frame line and the selection box.
#include "timeline/timeline_widget.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace posemls::ui {

namespace {

constexpr int kLabelWidth = TimelineLayout::kLabelWidth;
constexpr int kRulerHeight = TimelineLayout::kRulerHeight;
constexpr int kRowHeight = TimelineLayout::kRowHeight;
constexpr int kMarkerHalf = TimelineLayout::kMarkerHalf;

const QColor kSelectedFill(255, 165, 30);
const QColor kMarkerFill(220, 220, 220);
const QColor kMarkerOutline(30, 30, 30);
const QColor kCurrentFrame(70, 130, 230);

/// "12" for a whole frame, "12.25" otherwise.
QString frameText(double frame) {
  const double whole = std::round(frame);
  if (std::abs(frame - whole) < 1e-6) return QString::number(static_cast<qint64>(whole));
  return QString::number(frame, 'f', 2);
}

}  // namespace

void TimelineWidget::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().color(QPalette::Base));
  paintRows(painter);
  paintRuler(painter);
  // The current frame, across the ruler and the rows.
  const double x = xForFrame(currentFrame_);
  if (x >= kLabelWidth && x <= width()) {
    painter.setPen(QPen(kCurrentFrame, 1.5));
    painter.drawLine(QPointF(x, kRulerHeight - 4), QPointF(x, height()));
    const QString text = frameText(currentFrame_);
    const int w = painter.fontMetrics().horizontalAdvance(text) + 8;
    const QRectF label(x - w / 2.0, 2, w, kRulerHeight - 6);
    painter.setPen(Qt::NoPen);
    painter.setBrush(kCurrentFrame);
    painter.drawRoundedRect(label, 3, 3);
    painter.setPen(Qt::white);
    painter.drawText(label, Qt::AlignCenter, text);
  }
  if (mode_ == Mode::Box && !box_.isNull()) {
    painter.setPen(QPen(palette().color(QPalette::Highlight), 1, Qt::DashLine));
    QColor fill = palette().color(QPalette::Highlight);
    fill.setAlpha(40);
    painter.setBrush(fill);
    painter.drawRect(box_);
  }
}

void TimelineWidget::paintRuler(QPainter& painter) const {
  const QRect ruler = rulerRect();
  painter.fillRect(QRect(0, 0, width(), kRulerHeight), palette().color(QPalette::Button));
  if (clip_) {
    // The playback range, as a band along the ruler's bottom.
    const double x0 = xForFrame(clip_->startFrame);
    const double x1 = xForFrame(clip_->endFrame);
    painter.fillRect(QRectF(x0, kRulerHeight - 4, std::max(1.0, x1 - x0), 4), palette().color(QPalette::Mid));
  }
  const double viewFirst = layout_.viewFirst();
  const double viewLast = layout_.viewLast();
  const double pixelsPerFrame = (xForFrame(viewLast) - xForFrame(viewFirst)) / (viewLast - viewFirst);
  double step = 1.0;
  for (double base = 1.0; step * pixelsPerFrame < 50.0; base *= 10.0)
    for (double m : {1.0, 2.0, 5.0}) {
      step = base * m;
      if (step * pixelsPerFrame >= 50.0) break;
    }
  const double minor = step >= 5.0 && std::fmod(step, 5.0) == 0.0 ? step / 5.0 : step / 2.0;
  painter.setPen(palette().color(QPalette::ButtonText));
  painter.save();
  painter.setClipRect(ruler);
  if (minor >= 1.0 && minor * pixelsPerFrame >= 5.0)
    for (double f = std::ceil(viewFirst / minor) * minor; f <= viewLast; f += minor)
      painter.drawLine(QPointF(xForFrame(f), kRulerHeight - 4), QPointF(xForFrame(f), kRulerHeight));
  for (double f = std::ceil(viewFirst / step) * step; f <= viewLast; f += step) {
    const double x = xForFrame(f);
    painter.drawLine(QPointF(x, kRulerHeight - 9), QPointF(x, kRulerHeight));
    painter.drawText(QPointF(x + 3, kRulerHeight - 10), frameText(f));
  }
  painter.restore();
}

void TimelineWidget::paintRows(QPainter& painter) const {
  const QRect keys = keyAreaRect();
  painter.fillRect(QRect(0, kRulerHeight, kLabelWidth, height() - kRulerHeight), palette().color(QPalette::Window));
  const Clip* clip = shownClip();
  if (!clip) {
    painter.setPen(palette().color(QPalette::PlaceholderText));
    painter.drawText(keys, Qt::AlignCenter, tr("No animation clip"));
    return;
  }
  // Outside the playback range is shaded.
  const QColor outside = palette().color(QPalette::Base).darker(112);
  const double x0 = std::max<double>(keys.left(), xForFrame(clip_->startFrame));
  const double x1 = std::min<double>(keys.right() + 1, xForFrame(clip_->endFrame));
  painter.fillRect(QRectF(keys.left(), keys.top(), x0 - keys.left(), keys.height()), outside);
  painter.fillRect(QRectF(x1, keys.top(), keys.right() + 1 - x1, keys.height()), outside);

  painter.save();
  painter.setClipRect(QRect(0, kRulerHeight, width(), height() - kRulerHeight));
  painter.setRenderHint(QPainter::Antialiasing);
  for (int r = 0; r < rowCount(); ++r) {
    const TimelineRow& row = layout_.rows()[static_cast<std::size_t>(r)];
    const int top = layout_.rowTop(r);
    if (top + kRowHeight < kRulerHeight || top > height()) continue;
    if (r % 2 == 1) {
      QColor band = palette().color(QPalette::AlternateBase);
      band.setAlpha(90);
      painter.fillRect(QRect(0, top, width(), kRowHeight), band);
    }
    QFont font = painter.font();
    font.setBold(row.summary);
    painter.setFont(font);
    painter.setPen(palette().color(QPalette::WindowText));
    const QRect labelRect(6, top, kLabelWidth - 10, kRowHeight);
    painter.drawText(labelRect, Qt::AlignVCenter | Qt::AlignLeft,
                     painter.fontMetrics().elidedText(row.label, Qt::ElideMiddle, labelRect.width()));
    const double y = top + kRowHeight / 2.0;
    const double half = row.summary ? kMarkerHalf + 1.0 : kMarkerHalf;
    for (const TimelineMarker& m : TimelineLayout::markersOf(*clip, row)) {
      const double x = xForFrame(m.frame);
      if (x < keys.left() - half || x > width() + half) continue;
      QPainterPath diamond;
      diamond.moveTo(x, y - half);
      diamond.lineTo(x + half, y);
      diamond.lineTo(x, y + half);
      diamond.lineTo(x - half, y);
      diamond.closeSubpath();
      painter.setPen(QPen(kMarkerOutline, 1));
      painter.setBrush(anySelected(m) ? kSelectedFill : kMarkerFill);
      painter.drawPath(diamond);
    }
  }
  painter.restore();
}

}  // namespace posemls::ui
