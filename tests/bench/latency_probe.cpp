#include "latency_probe.h"

#include <QApplication>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLWidget>
#include <algorithm>
#include <cmath>

#include "xtest_input.h"

namespace posemls::bench {

LatencyProbe::LatencyProbe(QOpenGLWidget& canvas) : canvas_(&canvas) {
  qApp->installEventFilter(this);
  connect(&canvas, &QOpenGLWidget::frameSwapped, this, &LatencyProbe::swapped);
}

LatencyProbe::~LatencyProbe() { qApp->removeEventFilter(this); }

void LatencyProbe::reset(std::size_t inputs) {
  inputs_ = inputs;
  sent_ = std::make_unique<std::atomic<long long>[]>(inputs);
  for (std::size_t i = 0; i < inputs; ++i) sent_[i] = 0;
  motion_.clear();
  keys_ = false;
  delivered_ = painted_ = shown_ = -1;
  latencies_.clear();
  swaps_.clear();
  frameMs_.clear();
  paintedAt_ = 0;
}

void LatencyProbe::expectMotion(const std::vector<QPoint>& pixels) {
  reset(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) motion_[{pixels[i].x(), pixels[i].y()}] = long(i);
}

void LatencyProbe::expectKeys(int keys, const std::vector<int>& timed) {
  reset(std::size_t(std::max(keys, 0)));
  keys_ = true;
  timedKeys_ = timed;
}

void LatencyProbe::markSent(std::size_t index) {
  if (index < inputs_) sent_[index] = steadyNanoseconds();
}

bool LatencyProbe::eventFilter(QObject* watched, QEvent* event) {
  // The view draws what the inputs delivered so far made (a frame composed without it
  // shows nothing new of the mesh).
  if (watched == canvas_ && event->type() == QEvent::Paint) {
    painted_ = delivered_;
    paintedAt_ = steadyNanoseconds();
  }
  if (!event->spontaneous()) return QObject::eventFilter(watched, event);
  if (event->type() == QEvent::MouseMove && !motion_.empty()) {
    const QPoint at = static_cast<QMouseEvent*>(event)->globalPosition().toPoint();
    if (const auto it = motion_.find({at.x(), at.y()}); it != motion_.end()) delivered_ = std::max(delivered_, it->second);
  } else if (keys_ && (event->type() == QEvent::ShortcutOverride || event->type() == QEvent::KeyPress)) {
    const auto* key = static_cast<QKeyEvent*>(event);
    const std::pair<int, unsigned long long> press{key->key(), key->timestamp()};
    const bool timed = std::find(timedKeys_.begin(), timedKeys_.end(), key->key()) != timedKeys_.end();
    if (timed && press != lastKey_ && delivered_ + 1 < long(inputs_)) {
      lastKey_ = press;
      ++delivered_;
    }
  }
  return QObject::eventFilter(watched, event);
}

void LatencyProbe::swapped() {
  const long long now = steadyNanoseconds();
  swaps_.push_back(now);
  if (paintedAt_ > 0) frameMs_.push_back(double(now - paintedAt_) * 1e-6);
  paintedAt_ = 0;
  for (long i = shown_ + 1; i <= painted_; ++i)
    if (const long long sent = sent_[std::size_t(i)]; sent > 0) latencies_.push_back(double(now - sent) * 1e-6);
  shown_ = std::max(shown_, painted_);
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto rank = std::size_t(std::ceil(p / 100.0 * double(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

}  // namespace posemls::bench
