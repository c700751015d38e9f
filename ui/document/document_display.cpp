// The document's display: interactions, the display proxy while they last, and the full
// positions every reader outside the view gets (deformed on first use after the proxy).

#include <QElapsedTimer>
#include <exception>

#include "document/display_proxy.h"
#include "document/document.h"
#include "document/scene_loading.h"

namespace posemls::ui {

void Document::meshReplaced(DisplayBuffers display) {
  fullStale_ = showingProxy_ = false;
  // Made on the worker that read the mesh, when it was (on the GUI thread otherwise).
  const std::size_t vertices = rest_.vertexCount();
  const bool proxyWanted = DisplayProxy::targetFor(proxy_->targetSetting(), vertices) > 0;
  if (!display.fit(vertices)) display = prepareDisplay(rest_, proxyWanted);  // no copy for a proxy never built
  normalIndex_ = std::make_shared<const VertexNormals>(std::move(display.normalIndex));
  positions_ = std::move(display.positions);
  normals_ = std::move(display.normals);
  proxy_->rebuild(std::move(display.proxySource));
}

void Document::beginInteraction() { ++interactions_; }

void Document::endInteraction() {
  if (interactions_ == 0) return;
  if (--interactions_ == 0 && (showingProxy_ || fullStale_)) updateDisplay();
}

void Document::setProxySetting(int vertices) {
  if (vertices == proxy_->targetSetting()) return;
  proxy_->setTargetSetting(vertices);
  proxy_->rebuild(std::make_shared<const Mesh>(rest_));
  if (showingProxy_) updateDisplay();
}

int Document::proxySetting() const { return proxy_->targetSetting(); }

bool Document::updateProxy() {
  const bool wanted = interactions_ > 0 && proxy_->ready() && !editingRig_ && !rig().handles.empty() &&
                      pose_.locals.size() == rig().handles.size() && deformer() != nullptr;
  if (!wanted) {
    showingProxy_ = false;
    return false;
  }
  try {
    const Pose solved = solvedPose();
    globals_ = globalTransforms(rig(), solved);
    QElapsedTimer timer;
    timer.start();
    const double normalsMs = proxy_->deform(deformer_, poseRig(rig(), solved));
    timings_ = {double(timer.nsecsElapsed()) * 1e-6 - normalsMs, normalsMs, proxy_->mesh().mesh.vertexCount()};
    emit deformed(timings_.deformMs);
  } catch (const std::exception& e) {
    emit errorOccurred(QString::fromStdString(e.what()));
    showingProxy_ = false;
    return false;
  }
  showingProxy_ = true;
  fullStale_ = true;
  emit positionsChanged();
  return true;
}

std::vector<Eigen::Vector3f> Document::posedForDisplay(const Pose& pose, bool proxy) const {
  proxy = proxy && proxy_->ready();
  const Mesh& mesh = proxy ? proxy_->mesh().mesh : rest_;
  if (!deformer() || pose.locals.size() != rig().handles.size()) return mesh.positions;
  std::vector<Eigen::Vector3f> positions(mesh.positions.size());
  const Deformer& d = proxy ? proxy_->deformerFor(deformer_) : *deformer_;
  d.deform(poseRig(rig(), pose), positions);
  return positions;
}

void Document::ensureFullPositions() const {
  if (!fullStale_) return;
  fullStale_ = false;
  if (const Deformer* d = deformer()) {
    try {
      positions_.resize(rest_.positions.size());
      d->deform(poseRig(rig(), solvedPose()), positions_);
    } catch (const std::exception&) {
      positions_ = rest_.positions;  // as updateDisplay leaves them after a failed deform
    }
  }
  normalIndex_->compute(positions_, normals_);
}

const std::vector<Eigen::Vector3f>& Document::positions() const {
  ensureFullPositions();
  return positions_;
}

const std::vector<Eigen::Vector3f>& Document::normals() const {
  ensureFullPositions();
  return normals_;
}

}  // namespace posemls::ui
