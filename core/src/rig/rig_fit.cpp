// fitRig: checks its inputs, aligns the template (rig_fit_alignment.cpp), then places the
// joints parents first, runs the centring passes and the inside check, and sets the radii.

#include "posemls/rig/rig_fit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/rig/rig_ops.h"
#include "rig/rig_fit_internal.h"

namespace posemls {

using fit_detail::Alignment;
using fit_detail::chooseAlignment;
using fit_detail::kInf;
using fit_detail::Mat3;
using fit_detail::Section;
using fit_detail::Snapper;
using fit_detail::templateExtent;
using fit_detail::templateFrame;
using fit_detail::Vec3;

namespace {

struct Joint {
  Vec3 aligned = Vec3::Zero();  ///< where the alignment put it
  Vec3 position = Vec3::Zero();
  bool placed = false;
  std::vector<int> handles;      ///< handles with this joint as head or tail
  std::string label;             ///< "thigh.L head"
  bool centre = true;            ///< centred in the passes (not a head hanging off its parent)
  Vec3 placedAt = Vec3::Zero();  ///< where the bone placement left it, before the passes
};

/// How a placed handle moved: x -> fittedHead + rotation * (x - alignedHead).
struct Motion {
  Mat3 rotation = Mat3::Identity();
  Vec3 alignedHead = Vec3::Zero();
  Vec3 fittedHead = Vec3::Zero();
  Vec3 apply(const Vec3& x) const { return fittedHead + rotation * (x - alignedHead); }
};

/// One fit in the mesh's own frame (options.up unset).
FitResult fitOnce(const Rig& templateRig, const Mesh& mesh, const FitOptions& options) {
  const std::string where = "fitting rig '" + (templateRig.name.empty() ? std::string("template") : templateRig.name) + "'";
  validateRig(templateRig, "rig '" + templateRig.name + "'");
  if (templateRig.handles.empty()) throw RigError(where + ": the template has no handles");
  if (mesh.triangles.empty()) throw RigError(where + ": the mesh has no triangles");
  if (options.raysPerSection < 4 || options.centringIterations < 0 || !(options.sectionReach > 0.0f) ||
      !(options.radiusFraction > 0.0f) || !(options.orientationTolerance >= 0.0f && options.orientationTolerance < 1.0f))
    throw RigError(where +
                   ": an option is out of range (rays >= 4, iterations >= 0, reach and radius fraction > 0, "
                   "tolerance in [0, 1))");
  for (const Vec3& p : mesh.positions)
    if (!p.allFinite()) throw RigError(where + ": the mesh has a NaN or Inf position");

  const TriangleGrid grid(mesh);
  const Snapper snap(grid, options);
  const Alignment alignment = chooseAlignment(templateRig, mesh, grid, options, where);

  FitResult result;
  result.rotation = alignment.rotation;
  result.scale = alignment.scale;
  result.translation = alignment.translation;
  result.alignmentInside = alignment.inside;
  result.alignmentCovered = alignment.covered;

  // The aligned template.
  Rig aligned = templateRig;
  const auto place = [&](const Vec3& x) -> Vec3 { return alignment.scale * (alignment.rotation * x) + alignment.translation; };
  for (RigHandle& h : aligned.handles) {
    h.head = place(h.head);
    h.tail = h.type == HandleType::Point ? h.head : place(h.tail);
    h.radius *= alignment.scale;
  }
  aligned.symmetry.normal = (alignment.rotation * templateRig.symmetry.normal).normalized();
  aligned.symmetry.offset = aligned.symmetry.normal.dot(place(templateRig.symmetry.offset * templateRig.symmetry.normal));
  const Vec3 up = alignment.rotation * templateFrame(templateRig).col(1);
  const float height = alignment.scale * [&] {
    Vec3 lo, hi;
    templateExtent(templateRig, templateFrame(templateRig), options.radiusFraction, lo, hi);
    return hi.y() - lo.y();
  }();

  // Joints: a head within a hair of its parent's tail is glued to it.
  const int count = static_cast<int>(aligned.handles.size());
  const std::vector<int> order = parentFirstOrder(aligned);
  std::vector<int> headJoint(count, -1), tailJoint(count, -1);
  std::vector<Joint> joints;
  const float glue = 1e-4f * height;
  for (int h : order) {
    const RigHandle& handle = aligned.handles[h];
    const int parent = handle.parent;
    if (parent >= 0 && (handle.head - aligned.handles[parent].tail).norm() <= glue) {
      headJoint[h] = tailJoint[parent];
    } else {
      headJoint[h] = static_cast<int>(joints.size());
      joints.push_back(
          {handle.head, handle.head, false, {}, handle.name + (handle.type == HandleType::Point ? "" : " head"), true});
    }
    joints[headJoint[h]].handles.push_back(h);
    if (handle.type == HandleType::Point) {
      tailJoint[h] = headJoint[h];
    } else {
      tailJoint[h] = static_cast<int>(joints.size());
      joints.push_back({handle.tail, handle.tail, false, {h}, handle.name + " tail", true});
    }
  }
  const auto reachOf = [&](int h) { return options.sectionReach * aligned.handles[h].radius; };
  // The cross-section radius a bone expects around it (its radius is that fraction of it).
  const auto expectedOf = [&](int h) { return aligned.handles[h].radius / options.radiusFraction; };
  const auto alignedDir = [&](int h) -> Vec3 {
    const RigHandle& handle = aligned.handles[h];
    const Vec3 d = handle.tail - handle.head;
    return d.norm() > 0.0f ? Vec3(d.normalized()) : up;
  };

  // Snap, parents first.
  std::vector<Motion> motion(count);
  std::vector<Vec3> fittedDir(count, up);
  std::vector<Vec3> fittedHead(count, Vec3::Zero()), fittedTail(count, Vec3::Zero());
  // A head hanging off its parent (a shoulder off the chest) may slide along the parent,
  // from half its length back to a third beyond, to where the bone finds its limb best:
  // a character's proportions differ from the template's (a big head, a short torso).
  const auto slideAttachment = [&](int h, const Vec3& start, const Vec3& guess) -> Vec3 {
    const RigHandle& handle = aligned.handles[h];
    const int parent = handle.parent;
    const Vec3 along = fittedTail[parent] - fittedHead[parent];
    const float length = (handle.tail - handle.head).norm();
    const float margin = std::min(0.5f * handle.radius, 0.25f * length);
    Vec3 best = start;
    float bestCost = kInf;
    for (float offset : {0.0f, -0.1f, 0.1f, -0.2f, 0.2f, -0.3f, 0.3f, -0.4f, -0.5f}) {
      const Vec3 p = start + offset * along;
      if (!snap.inside(p)) continue;
      float run = 0.0f, cost = 0.0f;
      snap.findDirection(p, guess, length, margin, expectedOf(h), reachOf(h), run, &cost);
      cost += 2.0f * std::abs(offset);
      if (cost < bestCost) bestCost = cost, best = p;
    }
    return best;
  };
  for (int h : order) {
    const RigHandle& handle = aligned.handles[h];
    const int parent = handle.parent;
    const Motion parentMotion = parent >= 0 ? motion[parent] : Motion{Mat3::Identity(), Vec3::Zero(), Vec3::Zero()};
    const Vec3 guessDir = (parentMotion.rotation * alignedDir(h)).normalized();
    const Vec3 sectionAxis =
        handle.type == HandleType::Point || handle.halfLength() == 0.0f ? (parent >= 0 ? fittedDir[parent] : up) : guessDir;
    Joint& head = joints[headJoint[h]];
    if (!head.placed) {
      // A root is centred in its cross-section; a head hanging off its parent (a hip, a
      // shoulder) keeps its place relative to the parent: centring it would drag it to
      // the middle of the torso it starts in.
      Vec3 p = parent >= 0 ? parentMotion.apply(handle.head) : handle.head;
      snap.bringInside(p, sectionAxis, 0.5f * height, handle.radius);
      // (A root sits in the torso, whose section is wide: it gets twice the reach.)
      if (parent < 0) p = snap.centre(p, sectionAxis, 2.0f * reachOf(h), std::max(1, options.centringIterations), expectedOf(h));
      if (parent >= 0 && options.followLimbs && handle.type == HandleType::Ellipsoid && handle.halfLength() > 0.0f)
        p = slideAttachment(h, p, guessDir);
      head.position = p;
      head.placed = true;
      head.centre = parent < 0;
    }
    const Vec3 headPos = joints[headJoint[h]].position;
    if (handle.type == HandleType::Point) {
      fittedHead[h] = fittedTail[h] = headPos;
      motion[h] = {parentMotion.rotation, handle.head, headPos};
      fittedDir[h] = sectionAxis;
      continue;
    }
    const float length = (handle.tail - handle.head).norm();
    const float margin = std::min(0.5f * handle.radius, 0.25f * length);
    Vec3 dir = guessDir;
    float run = length + margin;
    if (options.followLimbs && snap.inside(headPos))
      dir = snap.findDirection(headPos, guessDir, length, margin, expectedOf(h), reachOf(h), run);
    Vec3 tail = headPos + std::clamp(run - margin, 0.0f, length) * dir;
    snap.bringInside(tail, dir, 0.5f * height, handle.radius);
    tail = snap.centre(tail, dir, reachOf(h), std::max(1, options.centringIterations), expectedOf(h));
    joints[tailJoint[h]].position = tail;
    joints[tailJoint[h]].placed = true;
    fittedHead[h] = headPos;
    fittedTail[h] = tail;
    const Vec3 d = tail - headPos;
    // A bone squeezed to under a third of its length says little about where its children point.
    const bool trusted = d.norm() >= 0.3f * length && d.norm() > 1e-6f * height;
    fittedDir[h] = d.norm() > 1e-6f * height ? Vec3(d.normalized()) : guessDir;
    motion[h] = {trusted ? Mat3(Eigen::Quaternionf::FromTwoVectors(alignedDir(h), fittedDir[h]).toRotationMatrix())
                         : parentMotion.rotation,
                 handle.head, headPos};
  }

  for (Joint& joint : joints) joint.placedAt = joint.position;
  // Centring passes over every joint, perpendicular to the bones that meet there.
  const auto currentDir = [&](int h) -> Vec3 {
    const Vec3 d = joints[tailJoint[h]].position - joints[headJoint[h]].position;
    return d.norm() > 1e-6f * height ? Vec3(d.normalized()) : fittedDir[h];
  };
  for (int it = 0; it < options.centringIterations; ++it) {
    for (Joint& joint : joints) {
      if (!joint.centre) continue;
      Vec3 axis = Vec3::Zero();
      float reach = kInf;
      for (int h : joint.handles) {
        const RigHandle& handle = aligned.handles[h];
        if (handle.type == HandleType::Point) axis += handle.parent >= 0 ? currentDir(handle.parent) : up;
        else
          axis += currentDir(h);
        reach = std::min(reach, reachOf(h));
      }
      if (!(axis.norm() > 1e-6f) || !std::isfinite(reach)) continue;
      // In all the passes a joint moves at most one expected cross-section radius.
      const float room = reach / options.sectionReach / options.radiusFraction - (joint.position - joint.placedAt).norm();
      if (room <= 0.0f) continue;
      joint.position = snap.centre(joint.position, axis.normalized(), reach, 1, room);
    }
  }

  // Every joint inside by winding number (of the mesh wound outward, so an inside-out or
  // mixed mesh gives +1 inside too); one outside gets one more try.
  Mesh outward;
  const bool reoriented = analyzeOrientation(mesh).orientation != SurfaceOrientation::Outward;
  if (reoriented) {
    outward = mesh;
    orientOutward(outward);
  }
  const Mesh& oriented = reoriented ? outward : mesh;
  const auto in = [&](const Vec3& p) { return windingNumber(oriented, p.cast<double>()) > 0.5; };
  for (Joint& joint : joints) {
    if (in(joint.position)) continue;
    Vec3 p = joint.position;
    const int h = joint.handles.front();
    if (snap.bringInside(p, currentDir(h), 0.5f * height, aligned.handles[h].radius) && in(p)) {
      joint.position = p;
      continue;
    }
    result.outside.push_back(joint.label);
  }

  // Write back, and set radii from the cross-sections.
  Rig& fitted = result.rig;
  fitted = aligned;
  for (int h = 0; h < count; ++h) {
    RigHandle& handle = fitted.handles[h];
    handle.head = joints[headJoint[h]].position;
    handle.tail = handle.type == HandleType::Point ? handle.head : joints[tailJoint[h]].position;
    const Vec3 axis = handle.type == HandleType::Point ? (handle.parent >= 0 ? currentDir(handle.parent) : up) : currentDir(h);
    float sectionRadius = kInf;
    const std::vector<float> at =
        handle.type == HandleType::Point ? std::vector<float>{0.0f} : std::vector<float>{0.25f, 0.5f, 0.75f};
    for (float f : at) {
      const Vec3 p = handle.head + f * (handle.tail - handle.head);
      if (!snap.inside(p)) continue;
      const Section s = snap.section(p, axis, 1.5f * reachOf(h));
      if (s.closedPairs > 0) sectionRadius = std::min(sectionRadius, s.meanHalfChord);
    }
    if (std::isfinite(sectionRadius) && sectionRadius > 0.0f)
      handle.radius = std::max(options.radiusFraction * sectionRadius, 1e-4f * height);
  }
  validateRig(fitted, where);

  // The per-chain report, and a failed chain replaced by its counterpart's mirror image.
  result.chains = checkRigChains(fitted, grid, options.radiusFraction);
  if (fit_detail::mirrorFailedChains(fitted, result.chains, grid, options.radiusFraction) > 0) {
    std::vector<std::string> still;
    for (const std::string& label : result.outside) {
      const auto space = label.rfind(' ');
      const int h = fitted.find(label.substr(0, space));
      const bool tail = space != std::string::npos && label.substr(space + 1) == "tail";
      if (h < 0 || !in(tail ? fitted.handles[h].tail : fitted.handles[h].head)) still.push_back(label);
    }
    result.outside = std::move(still);
  }
  for (ChainReport& chain : result.chains)
    for (int h : chain.handles)
      for (const std::string& label : result.outside)
        if (label.rfind(fitted.handles[h].name + " ", 0) == 0 || label == fitted.handles[h].name) {
          if (std::find(chain.failedJoints.begin(), chain.failedJoints.end(), label) == chain.failedJoints.end()) {
            chain.failedJoints.push_back(label);
            chain.problems.push_back("joint " + label + " outside the mesh by winding number");
          }
          chain.status = ChainStatus::Failed;
        }

  result.joints = static_cast<int>(joints.size());
  for (const Joint& joint : joints)
    if ((joint.position - joint.aligned).norm() > 0.01f * height) ++result.jointsMoved;
  return result;
}

}  // namespace

FitResult fitRig(const Rig& templateRig, const Mesh& mesh, const FitOptions& options) {
  // A given up axis: fit the mesh turned to +Y with only headings about up, turn the rig back.
  const auto attempt = [&](const FitOptions& o) -> FitResult {
    if (!o.up) return fitOnce(templateRig, mesh, o);
    const Mat3 toY = rotationToYUp(*o.up);
    Mesh turned = mesh;
    for (Vec3& p : turned.positions) p = toY * p;
    FitOptions yUp = o;
    yUp.up.reset();
    yUp.orientation = FitOrientation::YUp;
    FitResult r = fitOnce(templateRig, turned, yUp);
    rotateRig(r.rig, toY.transpose());
    r.rotation = toY.transpose() * r.rotation;
    r.translation = toY.transpose() * r.translation;
    return r;
  };
  FitResult result = attempt(options);
  if (result.failedChains() == 0) return result;
  // Chains failed: try the other orientation search and keep whichever fails fewer.
  FitOptions other = options;
  std::string label;
  if (options.up) {
    other.up.reset();
    other.orientation = FitOrientation::Auto;
    label = "orientation auto (every axis layout)";
  } else {
    other.up = detectUpAxis(mesh).axis;
    label = std::string("up ") + upAxisName(*other.up) + " (the detected up axis)";
  }
  std::vector<std::string> retries = result.retries;
  try {
    FitResult second = attempt(other);
    retries.push_back("retried with " + label + ": " + std::to_string(second.failedChains()) + " chain" +
                      (second.failedChains() == 1 ? "" : "s") + " failed against " + std::to_string(result.failedChains()) +
                      (second.failedChains() < result.failedChains() ? " (kept)" : " (not kept)"));
    if (second.failedChains() < result.failedChains()) result = std::move(second);
  } catch (const RigError& e) {
    retries.push_back("retried with " + label + ": " + e.what());
  }
  result.retries = std::move(retries);
  return result;
}

}  // namespace posemls
