// TimelineLayout: the timeline's rows and markers, frame <-> x mapping, scrolling and hit
// testing, as plain maths over a clip and a widget size.
#include "timeline/timeline_layout.h"

#include <QtGlobal>
#include <algorithm>
#include <cmath>
#include <utility>

namespace posemls::ui {

// ---- rows -------------------------------------------------------------------------------

void TimelineLayout::rebuildRows(const QStringList& filter, const Clip* clip, const QString& summaryLabel, int height) {
  rows_.clear();
  std::vector<std::string> names;
  if (!filter.isEmpty()) {
    for (const QString& name : filter) names.push_back(name.toStdString());
  } else if (clip) {
    for (const auto& [name, track] : clip->tracks) names.push_back(name);
  }
  if (names.size() > 1) rows_.push_back({summaryLabel, names, true});
  for (const std::string& name : names) rows_.push_back({QString::fromStdString(name), {name}, false});
  scrollY_ = std::clamp(scrollY_, 0, maxScroll(height));
}

bool TimelineLayout::showsHandle(const std::string& handle) const {
  return std::any_of(rows_.begin(), rows_.end(),
                     [&](const TimelineRow& row) { return !row.summary && row.handles.front() == handle; });
}

std::vector<TimelineMarker> TimelineLayout::markersOf(const Clip& clip, const TimelineRow& row) {
  std::vector<KeyId> keys;
  for (const std::string& name : row.handles) {
    const auto it = clip.tracks.find(name);
    if (it == clip.tracks.end()) continue;
    for (const auto& k : it->second.translation) keys.push_back({name, Channel::Translation, k.frame});
    for (const auto& k : it->second.rotation) keys.push_back({name, Channel::Rotation, k.frame});
    for (const auto& k : it->second.scale) keys.push_back({name, Channel::Scale, k.frame});
  }
  std::stable_sort(keys.begin(), keys.end(), [](const KeyId& a, const KeyId& b) { return a.frame < b.frame; });
  std::vector<TimelineMarker> markers;
  for (const KeyId& key : keys) {
    if (markers.empty() || key.frame - markers.back().frame > kFrameEpsilon) markers.push_back({key.frame, {}});
    markers.back().keys.push_back(key);
  }
  return markers;
}

std::vector<KeyId> TimelineLayout::shownKeys(const Clip& clip) const {
  std::vector<KeyId> keys;
  for (const TimelineRow& row : rows_)
    if (!row.summary)
      for (const TimelineMarker& m : markersOf(clip, row)) keys.insert(keys.end(), m.keys.begin(), m.keys.end());
  return keys;
}

// ---- view -------------------------------------------------------------------------------

void TimelineLayout::fitView(const Clip* clip) {
  double first = clip ? clip->startFrame : 0.0;
  double last = clip ? clip->endFrame : 60.0;
  if (clip)
    for (const KeyId& key : allKeys(*clip)) {
      first = std::min(first, key.frame);
      last = std::max(last, key.frame);
    }
  const double span = std::max(last - first, 1.0);
  const double pad = std::max(1.0, 0.03 * span);
  viewFirst_ = first - pad;
  viewLast_ = last + pad;
}

int TimelineLayout::maxScroll(int height) const {
  const int contentHeight = rowCount() * kRowHeight;
  return std::max(0, contentHeight - (height - kRulerHeight));
}

void TimelineLayout::scrollBy(int pixels, int height) { scrollY_ = std::clamp(scrollY_ + pixels, 0, maxScroll(height)); }

// ---- geometry ---------------------------------------------------------------------------

double TimelineLayout::xForFrame(double frame, int width) const {
  const double left = kLabelWidth + kAxisInset;
  const double right = std::max(left + 1.0, double(width - kRightMargin));
  return left + (frame - viewFirst_) / (viewLast_ - viewFirst_) * (right - left);
}

double TimelineLayout::frameAtX(double x, int width) const {
  const double left = kLabelWidth + kAxisInset;
  const double right = std::max(left + 1.0, double(width - kRightMargin));
  return viewFirst_ + (x - left) / (right - left) * (viewLast_ - viewFirst_);
}

QRect TimelineLayout::rulerRect(QSize size) { return QRect(kLabelWidth, 0, size.width() - kLabelWidth, kRulerHeight); }

QRect TimelineLayout::keyAreaRect(QSize size) {
  return QRect(kLabelWidth, kRulerHeight, size.width() - kLabelWidth, size.height() - kRulerHeight);
}

int TimelineLayout::rowTop(int row) const { return kRulerHeight + row * kRowHeight - scrollY_; }

int TimelineLayout::rowAt(int y) const {
  if (y < kRulerHeight) return -1;
  const int row = (y - kRulerHeight + scrollY_) / kRowHeight;
  return row < rowCount() ? row : -1;
}

// ---- hit testing ------------------------------------------------------------------------

std::optional<TimelineHit> TimelineLayout::markerAt(const Clip& clip, QPoint pos, int width) const {
  const int row = rowAt(pos.y());
  if (row < 0 || pos.x() < kLabelWidth) return std::nullopt;
  std::optional<TimelineHit> best;
  double bestDistance = kHitRadius + 0.5;
  for (TimelineMarker& m : markersOf(clip, rows_[static_cast<std::size_t>(row)])) {
    const double distance = std::abs(xForFrame(m.frame, width) - pos.x());
    if (distance < bestDistance) {
      bestDistance = distance;
      best = TimelineHit{row, std::move(m)};
    }
  }
  return best;
}

std::optional<QPoint> TimelineLayout::markerPosition(const Clip& clip, const std::string& handle, double frame,
                                                     QSize size) const {
  for (int r = 0; r < rowCount(); ++r) {
    const TimelineRow& row = rows_[static_cast<std::size_t>(r)];
    if (handle.empty() ? !row.summary : (row.summary || row.handles.front() != handle)) continue;
    const int y = rowTop(r) + kRowHeight / 2;
    if (y < kRulerHeight || y >= size.height()) return std::nullopt;
    for (const TimelineMarker& m : markersOf(clip, row))
      if (std::abs(m.frame - frame) <= 1e-4) return QPoint(qRound(xForFrame(m.frame, size.width())), y);
    return std::nullopt;
  }
  return std::nullopt;
}

std::vector<KeyId> TimelineLayout::keysInBox(const Clip& clip, QRect box, int width) const {
  std::vector<KeyId> keys;
  for (int r = 0; r < rowCount(); ++r) {
    const int y = rowTop(r) + kRowHeight / 2;
    for (const TimelineMarker& m : markersOf(clip, rows_[static_cast<std::size_t>(r)]))
      if (box.contains(QPoint(qRound(xForFrame(m.frame, width)), y))) keys.insert(keys.end(), m.keys.begin(), m.keys.end());
  }
  return keys;
}

}  // namespace posemls::ui
