// The viewport's onion skin: which frames get a ghost, when the cache is emptied, and
// the upload to the renderer's GhostRenderer.

#include <algorithm>
#include <cmath>

#include "document/display_proxy.h"
#include "document/display_state.h"
#include "document/document.h"
#include "document/weights_service.h"
#include "posemls/animation/animation.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/project/project.h"
#include "viewport/viewport.h"

namespace posemls::ui {

namespace {

const Eigen::Vector3f kBeforeTint(0.30f, 0.55f, 1.00f);  // sRGB: blue before, green after (as Blender)
const Eigen::Vector3f kAfterTint(0.35f, 0.95f, 0.40f);

}  // namespace

void Viewport::connectOnionSkin() {
  const auto edited = [this] { markGhostsChanged(true); };
  for (const auto signal : {&Document::rigChanged, &Document::clipChanged, &Document::optionsChanged, &Document::meshChanged}) {
    connect(&document_, signal, this, edited);
  }
  connect(&document_.weights(), &WeightsService::finished, this, edited);
  connect(&document_, &Document::editingRigChanged, this, [this] { markGhostsChanged(false); });
  connect(&document_, &Document::meshChanged, this, [this] { ghostTopologyDirty_ = true; });
  // Ghosts are drawn from the display proxy once it is built (a few ghosts of a big mesh
  // would cost as many full deformations): a new proxy is a new topology.
  connect(&document_.display().displayProxy(), &DisplayProxy::changed, this, [this] {
    ghostTopologyDirty_ = true;
    markGhostsChanged(true);
  });
  // A pose edit changes another frame only through its keys (clipChanged); a new current
  // frame moves the ghosts (keeping the cached ones still wanted).
  connect(&document_, &Document::poseChanged, this, [this] {
    if (document_.currentFrame() != ghostsFrame_) markGhostsChanged(false);
  });
}

void Viewport::setOnionSkin(bool on) {
  if (on == onion_.on) return;
  onion_.on = on;
  markGhostsChanged(false);
  emit onionSkinChanged(on);
}

void Viewport::setOnionFrames(int frames) {
  frames = std::clamp(frames, 1, ViewSettings::kMaxOnionFrames);
  if (frames == onion_.frames) return;
  onion_.frames = frames;
  markGhostsChanged(false);
  emit onionFramesChanged(frames);
}

void Viewport::setOnionStep(int step) {
  step = std::clamp(step, 1, ViewSettings::kMaxOnionStep);
  if (step == onion_.step) return;
  onion_.step = step;
  markGhostsChanged(false);
  emit onionStepChanged(step);
}

void Viewport::markGhostsChanged(bool edited) {
  if (edited) onionCache_.invalidate();
  ghostsDirty_ = true;
  if (onion_.on || edited) refresh();
}

void Viewport::updateGhosts(MeshRenderer& renderer) {
  if (ghostTopologyDirty_) {
    // The display proxy where one is built, else the full mesh, posed by the document.
    const bool proxy = document_.display().displayProxy().ready();
    GhostSource source;
    source.triangles = proxy ? document_.display().displayProxy().mesh().mesh.triangles : document_.restMesh().triangles;
    source.pose = [this, proxy](const Pose& pose) { return document_.display().posedPositions(document_.rig(), pose, proxy); };
    onionCache_.setSource(std::move(source));
    ghostTopologyDirty_ = false;
    ghostUploadDirty_ = true;
  }
  if (ghostUploadDirty_) {
    renderer.ghosts().setTriangles(onionCache_.source().triangles);
    ghostUploadDirty_ = false;
    ghostsDirty_ = true;
  }
  if (!ghostsDirty_) return;
  ghostsDirty_ = false;
  ghostsFrame_ = document_.currentFrame();
  std::vector<GhostMesh> ghosts;
  if (onion_.on && !document_.editingRig() && document_.deformer() && document_.project()) {
    const Clip& clip = document_.clip();
    const auto frames = OnionSkinCache::ghostFrames(ghostsFrame_, onion_.frames, onion_.step, clip.startFrame, clip.endFrame);
    onionCache_.keepOnly(frames);
    const auto sample = [&](double frame) { return evaluatePose(clip, document_.rig(), frame); };  // IK solved
    for (const double frame : frames) {
      const GhostShape* shape = onionCache_.at(frame, sample);
      if (!shape) continue;
      // Nearer ghosts are more opaque.
      const int k = int(std::lround(std::abs(frame - ghostsFrame_) / onion_.step));
      GhostMesh ghost{shape->positions, shape->normals, frame < ghostsFrame_ ? kBeforeTint : kAfterTint,
                      0.45f - 0.25f * float(k - 1) / float(std::max(onion_.frames, 1))};
      ghosts.push_back(std::move(ghost));
    }
  }
  renderer.ghosts().setGhosts(ghosts);
}

}  // namespace posemls::ui
