#include "document/display_proxy.h"

#include <atomic>

#include <sys/resource.h>
#include <QElapsedTimer>
#include <algorithm>

#include "common/background_task.h"
#include "posemls/animation/pose_evaluation.h"

namespace posemls::ui {

DisplayProxy::DisplayProxy(QObject* parent) : QObject(parent), task_(new BackgroundTask(this)) {}

DisplayProxy::~DisplayProxy() = default;

namespace {
std::atomic<bool> softwareRenderer{false};
}

void DisplayProxy::setSoftwareRenderer(bool software) { softwareRenderer = software; }

int DisplayProxy::autoTargetVertices() { return softwareRenderer ? kAutoTargetSoftwareVertices : kAutoTargetVertices; }

int DisplayProxy::autoAboveVertices() { return softwareRenderer ? kAutoAboveSoftwareVertices : kAutoAboveVertices; }

std::size_t DisplayProxy::targetFor(int setting, std::size_t vertexCount) {
  if (setting == 0) return 0;
  if (setting < 0) return vertexCount > std::size_t(autoAboveVertices()) ? std::size_t(autoTargetVertices()) : 0;
  const std::size_t target = std::max<std::size_t>(std::size_t(setting), 4);
  return vertexCount > 2 * target ? target : 0;  // hardly smaller: not worth a different picture
}

void DisplayProxy::setTargetSetting(int vertices) {
  if (vertices == setting_) return;
  setting_ = vertices < 0 ? -1 : vertices;
}

bool DisplayProxy::building() const { return task_->running(); }

void DisplayProxy::rebuild(std::shared_ptr<const Mesh> mesh) {
  task_->abandon();
  const bool had = proxy_ != nullptr;
  proxy_.reset();
  deformer_.reset();
  deformerSource_.reset();
  ++generation_;
  if (had) emit changed();
  const std::size_t target = mesh ? targetFor(setting_, mesh->vertexCount()) : 0;
  if (target == 0 || mesh->triangles.empty()) return;
  auto result = std::make_shared<std::shared_ptr<const DecimatedMesh>>();
  task_->restart(
      [mesh, target, result](const ProgressCallback& progress) {
        // A long build (a minute at 3M vertices) must not slow the view it is for: on 2
        // cores the GUI's parallel deform waits for whichever core this thread holds.
        // Nice 10 (a tenth of a core's share when both are busy), not SCHED_IDLE
        // (QThread::IdlePriority), which starves it while anything else runs.
        setpriority(PRIO_PROCESS, 0, 10);  // Linux: the calling thread only
        *result = std::make_shared<const DecimatedMesh>(decimateMesh(*mesh, target, progress));
      },
      [this, result](const QString& error, bool) {
        if (!error.isEmpty() || !*result) return;  // no proxy: the view draws the full mesh
        proxy_ = *result;
        normalIndex_ = VertexNormals(proxy_->mesh.triangles, proxy_->mesh.positions, /*weldSeams=*/true);
        positions_ = proxy_->mesh.positions;
        normalIndex_.compute(positions_, normals_);
        ++generation_;
        emit changed();
      });
}

const Deformer& DisplayProxy::deformerFor(const std::shared_ptr<Deformer>& full) {
  if (!deformer_ || deformerSource_.lock() != full) {
    deformer_ = std::make_unique<Deformer>(*full, proxy_->sourceVertex);
    deformerSource_ = full;
  }
  deformer_->setFrameOptions(full->options());
  return *deformer_;
}

double DisplayProxy::deform(const std::shared_ptr<Deformer>& full, const Rig& rig, const Pose& solved) {
  const Deformer& d = deformerFor(full);
  positions_.resize(proxy_->mesh.vertexCount());
  deformPose(d, rig, solved, positions_);
  QElapsedTimer timer;
  timer.start();
  normalIndex_.compute(positions_, normals_);
  return double(timer.nsecsElapsed()) * 1e-6;
}

void DisplayProxy::showRest() {
  positions_ = proxy_->mesh.positions;
  normalIndex_.compute(positions_, normals_);
}

}  // namespace posemls::ui
