#include "tools/marker_tool.h"

#include <QKeyEvent>
#include <QMouseEvent>

#include "common/eigen_qt.h"
#include "document/document.h"
#include "tools/limb_probe.h"
#include "viewport/overlay_scene.h"
#include "viewport/viewport.h"

namespace posemls::ui {

MarkerTool::MarkerTool(Viewport& viewport, Document& document) : viewport_(viewport), document_(document) {}

void MarkerTool::start(std::vector<MarkerMeaning> markers) {
  markers_ = std::move(markers);
  next_ = 0;
  order_.clear();
  placed_ = {};
  active_ = !markers_.empty();
  prompt();
  viewport_.refresh();
}

void MarkerTool::prompt() {
  if (!active_) return;
  if (next_ >= markers_.size()) {
    viewport_.showStatus(tr("Markers placed: Enter fits the template, Backspace takes the last back, Esc gives up"));
    return;
  }
  const MarkerMeaning& m = markers_[next_];
  viewport_.showStatus(tr("Marker %1 of %2, %3: click %4. Space skips it, Backspace takes the last back, "
                          "Enter fits with those placed, Esc gives up")
                           .arg(next_ + 1)
                           .arg(markers_.size())
                           .arg(QString::fromLatin1(m.marker.data(), int(m.marker.size())))
                           .arg(QString::fromLatin1(m.where.data(), int(m.where.size()))));
}

bool MarkerTool::placeAt(const Eigen::Vector2f& pixel) {
  if (!active_ || next_ >= markers_.size()) return false;
  const auto crossing = firstCrossing(document_.restGrid(), viewport_.rayAt(pixel));
  if (!crossing) {
    viewport_.showStatus(tr("No mesh under the cursor: click on the character"));
    return false;
  }
  const std::string name(markers_[next_].marker);
  placed_.points[name] = crossing->middle();  // in the limb, not on its skin
  order_.push_back(name);
  ++next_;
  viewport_.refresh();
  if (next_ >= markers_.size()) finish();
  else
    prompt();
  return true;
}

bool MarkerTool::mousePress(QMouseEvent* event) {
  if (!active_) return false;
  if (event->button() == Qt::LeftButton && !(event->modifiers() & Qt::AltModifier)) placeAt(toEigen(event->position()));
  return event->button() == Qt::LeftButton && !(event->modifiers() & Qt::AltModifier);  // Alt+drag still orbits
}

bool MarkerTool::keyPress(QKeyEvent* event) {
  if (!active_) return false;
  switch (event->key()) {
    case Qt::Key_Escape:
      cancel();
      emit cancelled();
      return true;
    case Qt::Key_Return:
    case Qt::Key_Enter: finish(); return true;
    case Qt::Key_Space:
      if (next_ < markers_.size()) ++next_;
      if (next_ >= markers_.size()) finish();
      else
        prompt();
      return true;
    case Qt::Key_Backspace:
      if (!order_.empty()) {
        placed_.points.erase(order_.back());
        order_.pop_back();
      }
      next_ = next_ > 0 ? next_ - 1 : 0;
      prompt();
      viewport_.refresh();
      return true;
    default: return false;  // the view's own keys (Ctrl+1, F) still work
  }
}

void MarkerTool::finish() {
  if (!active_) return;
  active_ = false;
  viewport_.showStatus(QString());
  viewport_.refresh();
  emit finished(placed_);
}

void MarkerTool::cancel(bool) {
  if (!active_) return;
  active_ = false;
  viewport_.showStatus(tr("Markers: given up"));
  viewport_.refresh();
}

void MarkerTool::decorate(OverlayScene& scene, HandleHighlight&) const {
  if (!active_) return;
  for (const auto& [name, p] : placed_.points) scene.addPoint(p, Eigen::Vector4f(1.0f, 0.85f, 0.1f, 1.0f));
}

}  // namespace posemls::ui
