// Two-bone IK: the analytic solve, planted feet, no flips, reach, and the chain's data.

#include <gtest/gtest.h>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/rig/ik.h"
#include "posemls/rig/rig_io.h"
#include "posemls/rig/rig_ops.h"
#include "test_handles.h"
#include "test_paths.h"

namespace posemls {
namespace {

// The bundled figure's skeleton (rigs/figure.json), with a chain on the left leg.
Rig figureWithLegChain() {
  Rig rig = loadRig(test::sourceDir() / "rigs" / "figure.json");
  rig.ikChains.push_back(makeIkChain(rig, rig.find("foot.L")));
  validateRig(rig, "figure");
  return rig;
}

Eigen::Vector3f pivot(const Rig& rig, const Pose& pose, const std::string& name) {
  const int i = rig.find(name);
  return globalTransforms(rig, pose)[i] * rig.handles[i].pivot();
}

TEST(Ik, MakeChainFromTheEndBone) {
  const Rig rig = figureWithLegChain();
  const IkChain& chain = rig.ikChains[0];
  EXPECT_EQ(chain.name, "foot.L.ik");
  EXPECT_EQ(chain.upper, "thigh.L");
  EXPECT_EQ(chain.lower, "shin.L");
  EXPECT_EQ(chain.end, "foot.L");
  EXPECT_TRUE(chain.target.isApprox(rig.handles[rig.find("foot.L")].head));
  EXPECT_TRUE(chain.targetParent.empty());
  // The knee bends forward (+Z) on the figure: the pole is in front of it.
  EXPECT_GT(chain.pole.z(), rig.handles[rig.find("shin.L")].head.z() + 0.1f);
  // A second chain on the same bones is refused; a root has no grandparent.
  EXPECT_THROW(makeIkChain(rig, rig.find("foot.L")), RigError);
  EXPECT_THROW(makeIkChain(rig, rig.find("chest")), RigError);
}

TEST(Ik, AChainMadeOnAPosedLegPlantsTheFootWhereItIsShown) {
  Rig rig = loadRig(test::sourceDir() / "rigs" / "figure.json");
  Pose pose = Pose::rest(rig.handles.size());
  pose.locals[std::size_t(rig.find("thigh.L"))].rotation = Eigen::AngleAxisf(0.6f, Eigen::Vector3f::UnitX());
  pose.locals[std::size_t(rig.find("shin.L"))].rotation = Eigen::AngleAxisf(-0.8f, Eigen::Vector3f::UnitX());
  pose.locals[std::size_t(rig.find("spine"))].translation = {0.02f, -0.05f, 0.03f};
  const Eigen::Vector3f shown = pivot(rig, pose, "foot.L");
  ASSERT_GT((shown - rig.handles[std::size_t(rig.find("foot.L"))].pivot()).norm(), 0.05f) << "the leg is posed";
  rig.ikChains.push_back(makeIkChain(rig, rig.find("foot.L"), globalTransforms(rig, pose)));
  validateRig(rig, "figure");
  EXPECT_LT((rig.ikChains[0].target - shown).norm(), 1e-6f);
  Pose solved = pose;
  solveIk(rig, restIkControls(rig), solved);
  EXPECT_LT((pivot(rig, solved, "foot.L") - shown).norm(), 1e-5f) << "adding the chain moved the foot";
  // The pole is in front of the posed knee, so the knee keeps bending the way it is shown.
  EXPECT_LT((pivot(rig, solved, "shin.L") - pivot(rig, pose, "shin.L")).norm(), 1e-4f);
}

TEST(Ik, RestControlsLeaveTheRestPoseAlone) {
  const Rig rig = figureWithLegChain();
  Pose pose = Pose::rest(rig.handles.size());
  solveIk(rig, restIkControls(rig), pose);
  for (const LocalTransform& l : pose.locals) EXPECT_TRUE(l.rotation.isApprox(Eigen::Quaternionf::Identity(), 1e-5f));
}

TEST(Ik, APlantedFootStaysOnItsTargetWhileTheHipsMove) {
  Rig rig = figureWithLegChain();
  Clip clip;
  clip.endFrame = 40;
  // The hips sink, sway and turn; the world-space target is never keyed: the foot is planted.
  insertKey(clip, "spine", TranslationKey{0, {0, 0, 0}});
  insertKey(clip, "spine", TranslationKey{20, {0.05f, -0.12f, 0.06f}});
  insertKey(clip, "spine", TranslationKey{40, {-0.04f, -0.05f, -0.05f}});
  insertKey(clip, "spine", RotationKey{0, Eigen::Quaternionf::Identity()});
  insertKey(clip, "spine", RotationKey{40, Eigen::Quaternionf(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitY()))});
  const Eigen::Vector3f planted = rig.ikChains[0].target;
  const Eigen::Vector3f footRest = rig.handles[rig.find("foot.L")].tail - rig.handles[rig.find("foot.L")].head;
  double worst = 0.0;
  for (int f = 0; f <= 40; ++f) {
    const Pose pose = evaluatePose(clip, rig, f);
    worst = std::max(worst, double((pivot(rig, pose, "foot.L") - planted).norm()));
    // The foot keeps its world orientation (the target is not turned).
    const int foot = rig.find("foot.L");
    const auto globals = globalTransforms(rig, pose);
    EXPECT_LT((globals[foot].linear() * footRest - footRest).norm(), 1e-4f) << "frame " << f;
  }
  EXPECT_LT(worst, 1e-5);
  // Without the chain the foot would have moved with the hips.
  Rig fk = rig;
  fk.ikChains.clear();
  EXPECT_GT((pivot(fk, evaluatePose(clip, fk, 20), "foot.L") - planted).norm(), 0.05f);
}

TEST(Ik, TheKneeNeverFlipsWhenTheTargetCrossesThePolePlane) {
  const Rig rig = figureWithLegChain();
  const IkChain& chain = rig.ikChains[0];
  const Eigen::Vector3f hip = rig.handles[rig.find("thigh.L")].head;
  // Sweep the target across the plane through hip and pole (sideways), and across the
  // plane through the hip facing the pole (fore and aft), in small steps.
  for (const Eigen::Vector3f& direction : {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 0, 1)}) {
    Eigen::Vector3f previousKnee = Eigen::Vector3f::Zero();
    for (int s = 0; s <= 200; ++s) {
      IkControls control;
      control.targetOffset = Eigen::Vector3f(0, 0.15f, 0) + (-0.35f + 0.7f * float(s) / 200.0f) * direction;
      Pose pose = Pose::rest(rig.handles.size());
      solveIk(rig, {control}, pose);
      const Eigen::Vector3f knee = pivot(rig, pose, "shin.L");
      const Eigen::Vector3f target = chain.target + control.targetOffset;
      const Eigen::Vector3f axis = (target - hip).normalized();
      const Eigen::Vector3f bend = (knee - hip) - (knee - hip).dot(axis) * axis;
      const Eigen::Vector3f poleSide = (chain.pole - hip) - (chain.pole - hip).dot(axis) * axis;
      EXPECT_GT(bend.dot(poleSide), 0.0f) << "step " << s;  // the knee points at the pole
      if (s > 0) {                                          // continuous: no jump
        EXPECT_LT((knee - previousKnee).norm(), 0.02f) << "step " << s;
      }
      previousKnee = knee;
      EXPECT_LT((pivot(rig, pose, "foot.L") - target).norm(), 1e-5f) << "step " << s;
    }
  }
}

TEST(Ik, AnUnreachableTargetStraightensTheChainTowardIt) {
  const Rig rig = figureWithLegChain();
  const Eigen::Vector3f hip = rig.handles[rig.find("thigh.L")].head;
  const float a = (rig.handles[rig.find("shin.L")].head - hip).norm();
  const float b = (rig.handles[rig.find("foot.L")].head - rig.handles[rig.find("shin.L")].head).norm();
  IkControls control;
  control.targetOffset = {0.4f, -0.6f, 0.3f};
  const Eigen::Vector3f target = rig.ikChains[0].target + control.targetOffset;
  Pose pose = Pose::rest(rig.handles.size());
  solveIk(rig, {control}, pose);
  const Eigen::Vector3f knee = pivot(rig, pose, "shin.L"), ankle = pivot(rig, pose, "foot.L");
  const Eigen::Vector3f toward = (target - hip).normalized();
  EXPECT_LT(((knee - hip).normalized() - toward).norm(), 1e-4f);   // straight ...
  EXPECT_LT(((ankle - hip).normalized() - toward).norm(), 1e-4f);  // ... and aimed at the target
  EXPECT_NEAR((ankle - hip).norm(), a + b, 1e-5f);                 // at full length
}

TEST(Ik, TheAnalyticSolveHitsReachableTargetsWithBoneLengthsKept) {
  const Eigen::Vector3f root(0.1f, 2.0f, -0.3f);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3f target = root + Eigen::Vector3f::Random() * 0.9f;
    const auto [middle, end] = solveTwoBone(root, 0.7f, 0.5f, target, root + Eigen::Vector3f(0, 0, 1), Eigen::Vector3f::UnitZ());
    EXPECT_NEAR((middle - root).norm(), 0.7f, 1e-5f);
    EXPECT_NEAR((end - middle).norm(), 0.5f, 1e-5f);
    const float d = (target - root).norm();
    if (d <= 1.2f && d >= 0.2f) {
      EXPECT_LT((end - target).norm(), 1e-5f);
    }
  }
}

TEST(Ik, BlendGoesFromFkToIk) {
  const Rig rig = figureWithLegChain();
  IkControls control;
  control.targetOffset = {0, 0.2f, 0.1f};
  Pose fk = Pose::rest(rig.handles.size());
  fk.locals[rig.find("thigh.L")].rotation = Eigen::AngleAxisf(0.4f, Eigen::Vector3f::UnitX());
  for (float blend : {0.0f, 0.5f, 1.0f}) {
    control.blend = blend;
    Pose pose = fk;
    solveIk(rig, {control}, pose);
    const float toTarget = (pivot(rig, pose, "foot.L") - (rig.ikChains[0].target + control.targetOffset)).norm();
    if (blend == 0.0f) {
      EXPECT_TRUE(pose.locals[rig.find("thigh.L")].rotation.isApprox(fk.locals[rig.find("thigh.L")].rotation));
    }
    if (blend == 0.5f) {
      EXPECT_GT(toTarget, 1e-3f);
    }
    if (blend == 1.0f) {
      EXPECT_LT(toTarget, 1e-5f);
    }
  }
}

TEST(Ik, TargetsInAParentsSpaceAndPoleHandles) {
  // An arm reaching for a target carried by the chest, its elbow aimed at a pole handle.
  Rig rig = loadRig(test::sourceDir() / "rigs" / "figure.json");
  RigHandle pole{{.name = "elbow_pole.L", .head = {0.5f, 1.25f, -0.5f}, .tail = {0.5f, 1.25f, -0.5f}, .radius = 0.02f},
                 rig.find("chest")};
  addHandle(rig, pole);
  IkChain chain = makeIkChain(rig, rig.find("hand.L"));
  chain.targetParent = "chest";
  chain.poleHandle = "elbow_pole.L";
  rig.ikChains.push_back(chain);
  validateRig(rig, "figure");
  Clip clip;
  insertKey(clip, "chest", RotationKey{0, Eigen::Quaternionf(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitY()))});
  insertKey(clip, chain.name, TranslationKey{0, {-0.1f, 0.1f, 0.15f}});
  const Pose pose = evaluatePose(clip, rig, 0);
  const auto globals = globalTransforms(rig, pose);
  const Eigen::Vector3f target = globals[rig.find("chest")] * (chain.target + Eigen::Vector3f(-0.1f, 0.1f, 0.15f));
  EXPECT_LT((pivot(rig, pose, "hand.L") - target).norm(), 1e-5f);
  // The elbow bends toward the pole handle (behind the arm, -Z in the chest's frame).
  const Eigen::Vector3f shoulder = pivot(rig, pose, "upper_arm.L"), elbow = pivot(rig, pose, "forearm.L");
  const Eigen::Vector3f axis = (target - shoulder).normalized();
  const Eigen::Vector3f polePos = globals[rig.find("elbow_pole.L")] * pole.head;
  const auto across = [&](const Eigen::Vector3f& p) { return Eigen::Vector3f((p - shoulder) - (p - shoulder).dot(axis) * axis); };
  EXPECT_GT(across(elbow).normalized().dot(across(polePos).normalized()), 0.99f);
}

TEST(Ik, RigEditsKeepOrDropChains) {
  Rig rig = figureWithLegChain();
  renameHandle(rig, rig.find("shin.L"), "calf.L");
  EXPECT_EQ(rig.ikChains.at(0).lower, "calf.L");
  validateRig(rig, "figure");
  reparentHandle(rig, rig.find("foot.L"), rig.find("spine"));  // no longer a chain
  EXPECT_TRUE(rig.ikChains.empty());
  Rig other = figureWithLegChain();
  removeHandle(other, other.find("thigh.L"));
  EXPECT_TRUE(other.ikChains.empty());
  validateRig(other, "figure");
}

TEST(Ik, ValidationNamesTheChainAndTheProblem) {
  const Rig good = figureWithLegChain();
  const auto error = [&](const std::function<void(IkChain&)>& edit) {
    Rig rig = good;
    edit(rig.ikChains[0]);
    return test::errorOf<RigError>([&] { validateRig(rig, "rig 'f.json'"); });
  };
  EXPECT_EQ(error([](IkChain& c) { c.upper = "thygh.L"; }),
            "rig 'f.json': ik chain 'foot.L.ik': upper bone 'thygh.L' does not exist");
  EXPECT_EQ(
      error([](IkChain& c) { c.upper = "spine"; }),
      "rig 'f.json': ik chain 'foot.L.ik': 'shin.L' is not a child of 'spine' (a chain is upper, its child, its grandchild)");
  EXPECT_EQ(
      error([](IkChain& c) { c.end = "tail"; }),
      "rig 'f.json': ik chain 'foot.L.ik': 'tail' is not a child of 'shin.L' (a chain is upper, its child, its grandchild)");
  EXPECT_EQ(error([&](IkChain& c) { c.pole = good.handles[good.find("thigh.L")].head * 0.5f + c.target * 0.5f; }),
            "rig 'f.json': ik chain 'foot.L.ik': the pole lies on the chain (on the line from 'thigh.L' to 'foot.L'): it must be "
            "off to the side the middle joint bends to");
  EXPECT_EQ(error([](IkChain& c) { c.poleHandle = "foot.L"; }),
            "rig 'f.json': ik chain 'foot.L.ik': pole handle 'foot.L' moves with the chain (it is 'thigh.L' or below it)");
  EXPECT_EQ(error([](IkChain& c) { c.targetParent = "shin.L"; }),
            "rig 'f.json': ik chain 'foot.L.ik': target parent 'shin.L' moves with the chain (it is 'thigh.L' or below it)");
  EXPECT_EQ(error([](IkChain& c) { c.name = "spine"; }),
            "rig 'f.json': ik chain 'spine': the name 'spine' is also a handle's name");
  EXPECT_EQ(error([](IkChain& c) { c.blend = 1.5f; }),
            "rig 'f.json': ik chain 'foot.L.ik': blend must be in [0, 1], got 1.500000");
  Rig twice = good;
  twice.ikChains.push_back(good.ikChains[0]);
  twice.ikChains[1].name = "again";
  EXPECT_EQ(test::errorOf<RigError>([&] { validateRig(twice, "rig 'f.json'"); }),
            "rig 'f.json': ik chain 'again': 'thigh.L' is already in the chain 'foot.L.ik'");
}

}  // namespace
}  // namespace posemls
