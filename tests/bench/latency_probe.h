#pragma once
// The window benchmark's clock: which scripted input (XTestInput) each event delivered to
// the application was, and the frame (QOpenGLWidget::frameSwapped) that first showed it.
// An input counts as shown by the first frame swapped whose view was drawn after it, or a
// later input of the same script, reached the application: motion the X reader merged is
// shown with the motion it was merged into; a frame that only composed other widgets
// (the timeline's playhead) shows nothing of it.

#include <QObject>
#include <QPoint>
#include <atomic>
#include <map>
#include <memory>
#include <utility>
#include <vector>

class QOpenGLWidget;

namespace posemls::bench {

class LatencyProbe : public QObject {
 public:
  explicit LatencyProbe(QOpenGLWidget& canvas);
  ~LatencyProbe() override;

  /// A new script of pointer motion to these screen pixels (distinct), or of `keys` presses
  /// of the keys `timed` (Qt::Key; presses of other keys are not part of the script).
  void expectMotion(const std::vector<QPoint>& pixels);
  void expectKeys(int keys, const std::vector<int>& timed);
  /// Called by the feeding thread just before input `index` of the script is made.
  void markSent(std::size_t index);

  /// Inputs of the script delivered so far, and shown.
  std::size_t delivered() const { return std::size_t(delivered_ + 1); }
  std::size_t shown() const { return std::size_t(shown_ + 1); }
  /// Milliseconds from each shown input to its frame, in the order shown.
  const std::vector<double>& latenciesMs() const { return latencies_; }
  /// Frames swapped since the script began, and their times (steady nanoseconds).
  const std::vector<long long>& swaps() const { return swaps_; }
  /// Per frame that drew the view: milliseconds from its paint event to the swap (the
  /// view's drawing, the window's composition, the swap).
  const std::vector<double>& frameMs() const { return frameMs_; }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void reset(std::size_t inputs);
  void swapped();

  std::unique_ptr<std::atomic<long long>[]> sent_;
  std::size_t inputs_ = 0;
  std::map<std::pair<int, int>, long> motion_;  // screen pixel -> input index
  bool keys_ = false;
  std::vector<int> timedKeys_;
  std::pair<int, unsigned long long> lastKey_{0, 0};  // key and X time: the copies of one press
  QOpenGLWidget* canvas_;
  long delivered_ = -1, painted_ = -1, shown_ = -1;
  long long paintedAt_ = 0;
  std::vector<double> frameMs_;
  std::vector<double> latencies_;
  std::vector<long long> swaps_;
};

/// p-th percentile (0..100) of `values`, nearest rank; 0 if empty.
double percentile(std::vector<double> values, double p);

}  // namespace posemls::bench
