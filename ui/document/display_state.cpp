#include "document/display_state.h"

#include <QElapsedTimer>
#include <algorithm>
#include <exception>
#include <utility>

#include "document/display_proxy.h"
#include "document/scene_loading.h"
#include "document/weights_job.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"

namespace posemls::ui {

namespace {

double millisecondsSince(const QElapsedTimer& timer) { return double(timer.nsecsElapsed()) * 1e-6; }

bool sameTransforms(const std::vector<Eigen::Affine3f>& a, const std::vector<Eigen::Affine3f>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const Eigen::Affine3f& x, const Eigen::Affine3f& y) { return x.matrix() == y.matrix(); });
}

}  // namespace

DisplayState::DisplayState(QObject* parent) : QObject(parent), proxy_(new DisplayProxy(this)) {
  connect(proxy_, &DisplayProxy::changed, this, [this] {
    if (interacting()) render();  // a proxy ready mid-drag takes over at once
  });
}

DisplayState::~DisplayState() = default;

void DisplayState::setRestMesh(const Mesh& rest, DisplayBuffers display) {
  rest_ = &rest;
  fullStale_ = showingProxy_ = false;
  // Made on the worker that read the mesh, when it was (on the GUI thread otherwise).
  const std::size_t vertices = rest.vertexCount();
  const bool proxyWanted = DisplayProxy::targetFor(proxy_->targetSetting(), vertices) > 0;
  if (!display.fit(vertices)) display = prepareDisplay(rest, proxyWanted);  // no copy for a proxy never built
  normalIndex_ = std::make_shared<const VertexNormals>(std::move(display.normalIndex));
  positions_ = std::move(display.positions);
  normals_ = std::move(display.normals);
  proxy_->rebuild(std::move(display.proxySource));
}

void DisplayState::showRest(const Rig& rig) {
  shown_ = {rig, std::nullopt, nullptr};
  render();
}

void DisplayState::showPose(const Rig& rig, const Pose& solved, std::shared_ptr<Deformer> deformer) {
  shown_ = {rig, solved, std::move(deformer)};
  render();
}

void DisplayState::render() {
  if (!rest_) return;
  if (renderProxy()) return;
  fullStale_ = false;
  timings_ = {0.0, 0.0, rest_->vertexCount()};
  // Normals only for positions that changed: at a million vertices they cost 10-35 ms, and
  // the rest mesh's (shown on opening) came from the reader's thread.
  bool moved = true;
  try {
    if (!shown_.solved) {
      globals_.assign(shown_.rig.handles.size(), Eigen::Affine3f::Identity());
      moved = positions_ != rest_->positions || normals_.size() != rest_->positions.size();
      if (moved) positions_ = rest_->positions;
    } else {
      globals_ = globalTransforms(shown_.rig, *shown_.solved);
      if (shown_.deformer) {
        QElapsedTimer timer;
        timer.start();
        positions_.resize(rest_->positions.size());
        deformPose(*shown_.deformer, shown_.rig, *shown_.solved, positions_);
        timings_.deformMs = millisecondsSince(timer);
        emit deformed(timings_.deformMs);
      } else {
        moved = false;  // the last positions stay until the weights arrive
      }
    }
  } catch (const std::exception& e) {
    // A failed deformation (a non-finite result names its handle) shows the rest mesh and
    // the message, never NaN positions that draw nothing.
    positions_ = rest_->positions;
    moved = true;
    emit failed(QString::fromStdString(e.what()));
  }
  if (moved) {
    QElapsedTimer normalsTimer;
    normalsTimer.start();
    normalIndex_->compute(positions_, normals_);
    timings_.normalsMs = millisecondsSince(normalsTimer);
  }
  emit positionsChanged();
}

bool DisplayState::renderProxy() {
  const bool wanted = interactions_ > 0 && proxy_->ready() && shown_.solved && shown_.deformer;
  if (!wanted) {
    showingProxy_ = false;
    return false;
  }
  try {
    globals_ = globalTransforms(shown_.rig, *shown_.solved);
    QElapsedTimer timer;
    timer.start();
    const double normalsMs = proxy_->deform(shown_.deformer, shown_.rig, *shown_.solved);
    timings_ = {millisecondsSince(timer) - normalsMs, normalsMs, proxy_->mesh().mesh.vertexCount()};
    emit deformed(timings_.deformMs);
  } catch (const std::exception& e) {
    emit failed(QString::fromStdString(e.what()));
    showingProxy_ = false;
    return false;
  }
  showingProxy_ = true;
  fullStale_ = true;
  emit positionsChanged();
  return true;
}

bool DisplayState::showPrecomputed(const Rig& rig, const Pose& solved, std::shared_ptr<Deformer> deformer, BuiltDeformer& built) {
  if (!rest_ || built.globals.empty() || built.positions.size() != rest_->positions.size() || interacting()) return false;
  try {
    std::vector<Eigen::Affine3f> globals = globalTransforms(rig, solved);
    if (!sameTransforms(globals, built.globals)) return false;
    globals_ = std::move(globals);
  } catch (const std::exception&) {
    return false;  // showPose reports it
  }
  shown_ = {rig, solved, std::move(deformer)};
  fullStale_ = showingProxy_ = false;
  positions_ = std::move(built.positions);
  normals_ = std::move(built.normals);
  timings_ = {built.deformMs, built.normalsMs, rest_->vertexCount()};
  emit deformed(timings_.deformMs);
  emit positionsChanged();
  return true;
}

void DisplayState::setDisplayedPositions(const std::vector<Eigen::Vector3f>& positions) {
  const std::size_t expected = rest_ ? rest_->positions.size() : 0;
  if (positions.size() != expected) {
    throw Error("displayed positions: " + std::to_string(positions.size()) + " given, expected " + std::to_string(expected) +
                " (the rest mesh's vertex count)");
  }
  positions_ = positions;
  fullStale_ = showingProxy_ = false;
  normalIndex_->compute(positions_, normals_);
  emit positionsChanged();
}

std::vector<Eigen::Vector3f> DisplayState::posedPositions(const Rig& rig, const Pose& pose, bool proxy) const {
  proxy = proxy && proxy_->ready();
  const Mesh& mesh = proxy ? proxy_->mesh().mesh : *rest_;
  if (!shown_.deformer || pose.locals.size() != rig.handles.size()) return mesh.positions;
  std::vector<Eigen::Vector3f> positions(mesh.positions.size());
  const Deformer& d = proxy ? proxy_->deformerFor(shown_.deformer) : *shown_.deformer;
  deformPose(d, rig, pose, positions);
  return positions;
}

void DisplayState::beginInteraction() { ++interactions_; }

void DisplayState::endInteraction() {
  if (interactions_ == 0) return;
  if (--interactions_ == 0 && (showingProxy_ || fullStale_)) render();
}

void DisplayState::setProxySetting(int vertices) {
  if (vertices == proxy_->targetSetting()) return;
  proxy_->setTargetSetting(vertices);
  proxy_->rebuild(rest_ ? std::make_shared<const Mesh>(*rest_) : nullptr);
  if (showingProxy_) render();
}

int DisplayState::proxySetting() const { return proxy_->targetSetting(); }

void DisplayState::ensureFullPositions() const {
  if (!fullStale_) return;
  fullStale_ = false;
  if (shown_.deformer && shown_.solved) {
    try {
      positions_.resize(rest_->positions.size());
      deformPose(*shown_.deformer, shown_.rig, *shown_.solved, positions_);
    } catch (const std::exception&) {
      positions_ = rest_->positions;  // as render() leaves them after a failed deform
    }
  }
  normalIndex_->compute(positions_, normals_);
}

const std::vector<Eigen::Vector3f>& DisplayState::positions() const {
  ensureFullPositions();
  return positions_;
}

const std::vector<Eigen::Vector3f>& DisplayState::normals() const {
  ensureFullPositions();
  return normals_;
}

}  // namespace posemls::ui
