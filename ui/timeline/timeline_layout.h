#pragma once
// The timeline's geometry without a widget: rows and their key markers, the visible frame
// range (frame <-> x), the vertical scroll, and hit testing of markers and boxes.

#include <QPoint>
#include <QRect>
#include <QSize>
#include <QString>
#include <QStringList>
#include <optional>
#include <string>
#include <vector>

#include "posemls/animation/animation.h"

namespace posemls::ui {

/// One row of markers: a handle's, or the summary row holding every shown handle's keys.
struct TimelineRow {
  QString label;
  std::vector<std::string> handles;  ///< the summary row's: every shown handle
  bool summary = false;
};

/// One diamond: the keys of a row at one frame.
struct TimelineMarker {
  double frame = 0.0;
  std::vector<KeyId> keys;
};

/// A marker under the pointer, and its row.
struct TimelineHit {
  int row = -1;
  TimelineMarker marker;
};

/// The layout of a timeline widget of a given size: a label column on the left, the frame
/// ruler on top and the rows of markers below it. Positions are in widget pixels.
class TimelineLayout {
 public:
  static constexpr int kLabelWidth = 96;   ///< the handle names' column
  static constexpr int kRulerHeight = 24;  ///< the frame ruler strip on top
  static constexpr int kRowHeight = 20;    ///< one row of markers
  static constexpr int kAxisInset = 10;    ///< from the label column to the first frame's x
  static constexpr int kRightMargin = 14;  ///< from the last frame's x to the right edge
  static constexpr int kMarkerHalf = 5;    ///< half the diagonal of a diamond
  static constexpr int kHitRadius = 7;     ///< how near a click must be to a diamond's centre

  // ---- rows ---------------------------------------------------------------------------
  /// One row per name of `filter`, or, when it is empty, per track of `clip` (if any);
  /// with more than one row, a summary row labelled `summaryLabel` on top. Clamps the
  /// scroll to a widget `height` pixels high.
  void rebuildRows(const QStringList& filter, const Clip* clip, const QString& summaryLabel, int height);
  const std::vector<TimelineRow>& rows() const { return rows_; }
  int rowCount() const { return static_cast<int>(rows_.size()); }
  /// Whether a (non-summary) row shows `handle`.
  bool showsHandle(const std::string& handle) const;

  /// The markers of `row` in `clip`, by frame: keys within kFrameEpsilon share one.
  static std::vector<TimelineMarker> markersOf(const Clip& clip, const TimelineRow& row);
  /// Every key of `clip` the (non-summary) rows show.
  std::vector<KeyId> shownKeys(const Clip& clip) const;

  // ---- view ---------------------------------------------------------------------------
  /// Frames the playback range of `clip` and all its keys, with a little padding
  /// (frames 0 to 60 without a clip).
  void fitView(const Clip* clip);
  double viewFirst() const { return viewFirst_; }  ///< the frame at the left end of the key area
  double viewLast() const { return viewLast_; }    ///< the frame at its right end
  /// Scrolls the rows by `pixels` (positive: down the list), within a widget `height` high.
  void scrollBy(int pixels, int height);

  // ---- geometry, in a widget of `size` -------------------------------------------------
  double xForFrame(double frame, int width) const;
  /// The frame at x, not snapped.
  double frameAtX(double x, int width) const;
  static QRect rulerRect(QSize size);
  static QRect keyAreaRect(QSize size);
  /// The y of the top of `row` (scrolled).
  int rowTop(int row) const;
  /// The row at `y`, or -1.
  int rowAt(int y) const;

  // ---- hit testing --------------------------------------------------------------------
  /// The marker of `clip` nearest `pos` in the row under it, within kHitRadius.
  std::optional<TimelineHit> markerAt(const Clip& clip, QPoint pos, int width) const;
  /// The centre of the marker at `frame` in the row of `handle` (the summary row for an
  /// empty name), or nullopt if that row or marker is not shown.
  std::optional<QPoint> markerPosition(const Clip& clip, const std::string& handle, double frame, QSize size) const;
  /// The keys of every marker whose centre lies in `box`, row by row.
  std::vector<KeyId> keysInBox(const Clip& clip, QRect box, int width) const;

 private:
  int maxScroll(int height) const;

  std::vector<TimelineRow> rows_;
  double viewFirst_ = 0.0;
  double viewLast_ = 60.0;
  int scrollY_ = 0;  ///< rows scrolled up, in pixels
};

}  // namespace posemls::ui
