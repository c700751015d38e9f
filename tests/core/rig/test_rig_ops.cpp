// Rig operations: add, remove, rename, reparent, mirror; side names, colours and the
// deformer settings a rig carries.

#include <gtest/gtest.h>

#include <functional>

#include "posemls/base/errors.h"
#include "posemls/rig/rig_ops.h"
#include "test_handles.h"

namespace posemls {
namespace {

std::string errorOf(const std::function<void()>& f) { return test::errorOf<RigError>(f); }
using test::bone;
using test::point;

/// spine (centre) with a left arm chain: upper_arm.L -> forearm.L -> hand.L (a point).
Rig armRig() {
  Rig rig;
  rig.name = "arm";
  rig.handles.push_back(bone("spine", {0, 1, 0}, {0, 1.5f, 0}, -1, 0.1f));
  rig.handles.push_back(bone("upper_arm.L", {0.1f, 1.4f, 0.0f}, {0.4f, 1.3f, -0.05f}, 0));
  rig.handles.push_back(bone("forearm.L", {0.4f, 1.3f, -0.05f}, {0.65f, 1.2f, 0.02f}, 1, 0.04f));
  rig.handles.push_back(point("hand.L", {0.72f, 1.17f, 0.03f}, 2));
  rig.handles[2].influence = 1.5f;
  rig.handles[2].alpha = 1.0f;
  validateRig(rig, "rig 'arm'");
  return rig;
}

TEST(RigOps, UniqueNamesCountOnLikeBlender) {
  Rig rig;
  EXPECT_EQ(rig.handles.size(), 0u);
  EXPECT_EQ(addHandle(rig, bone("", {0, 0, 0}, {0, 1, 0}, -1)), 0);
  EXPECT_EQ(rig.handles[0].name, "bone");
  addHandle(rig, bone("bone", {0, 1, 0}, {0, 2, 0}, 0));
  addHandle(rig, bone("bone", {0, 2, 0}, {0, 3, 0}, 1));
  EXPECT_EQ(rig.handles[1].name, "bone.001");
  EXPECT_EQ(rig.handles[2].name, "bone.002");
  EXPECT_EQ(uniqueHandleName(rig, "bone.001"), "bone.003");
  EXPECT_EQ(uniqueHandleName(rig, "hand.L"), "hand.L");
  addHandle(rig, bone("hand.L", {0, 3, 0}, {0, 4, 0}, 2));
  EXPECT_EQ(uniqueHandleName(rig, "hand.L"), "hand.L.001");
  EXPECT_EQ(sideOfName("hand.L.001"), HandleSide::Left);
}

TEST(RigOps, AddRefusesAnInvalidHandleAndLeavesTheRig) {
  Rig rig = armRig();
  RigHandle bad = bone("bad", {0, 0, 0}, {1, 0, 0}, 0);
  bad.radius = -1.0f;
  EXPECT_EQ(errorOf([&] { addHandle(rig, bad); }), "rig 'arm': handle 4 'bad': radius must be positive, got -1.000000");
  bad.radius = 0.1f;
  bad.parent = 9;
  EXPECT_EQ(errorOf([&] { addHandle(rig, bad); }), "rig 'arm': handle 4 'bad': parent index out of range");
  bad.parent = 0;
  bad.mirror = "nobody";
  EXPECT_EQ(errorOf([&] { addHandle(rig, bad); }), "rig 'arm': handle 4 'bad': mirror 'nobody' does not exist");
  EXPECT_EQ(rig.handles.size(), 4u);
}

TEST(RigOps, RemoveReparentsTheChildrenToTheRemovedParent) {
  Rig rig = armRig();
  rig.handles[0].mirror.clear();
  rig.handles[3].mirror = "spine";  // an explicit mirror naming... the removed one, below
  rig.handles[0].mirror = "hand.L";
  validateRig(rig, "rig 'arm'");
  removeHandle(rig, 1);  // upper_arm.L
  ASSERT_EQ(rig.handles.size(), 3u);
  EXPECT_EQ(rig.handles[1].name, "forearm.L");
  EXPECT_EQ(rig.handles[1].parent, 0) << "forearm.L hangs from spine now";
  EXPECT_EQ(rig.handles[2].parent, 1) << "hand.L still hangs from forearm.L (index shifted)";
  removeHandle(rig, 0);  // the root: its children become roots; mirrors naming it are cleared
  EXPECT_EQ(rig.handles[0].parent, -1);
  EXPECT_TRUE(rig.handles[1].mirror.empty());
  EXPECT_NO_THROW(validateRig(rig, "rig 'arm'"));
  EXPECT_EQ(errorOf([&] { removeHandle(rig, 5); }), "rig 'arm': no handle 5 (the rig has 2 handles)");
}

TEST(RigOps, RenameKeepsParentsAndUpdatesMirrors) {
  Rig rig = armRig();
  mirrorHandles(rig, 1, true);
  rig.handles[0].mirror.clear();
  RigHandle ear = point("ear_front", {0, 1.6f, 0.1f}, 0);
  ear.mirror = "ear_back";
  RigHandle back = point("ear_back", {0, 1.6f, -0.1f}, 0);
  rig.handles.push_back(back);
  addHandle(rig, ear);
  renameHandle(rig, rig.find("ear_back"), "ear_rear");
  EXPECT_EQ(rig.handles[rig.find("ear_front")].mirror, "ear_rear");
  EXPECT_EQ(mirrorOf(rig, rig.find("ear_rear")), rig.find("ear_front"));
  renameHandle(rig, 1, "arm_upper.L");
  EXPECT_EQ(rig.handles[2].parent, 1);
  EXPECT_EQ(rig.handles[1].name, "arm_upper.L");
  EXPECT_NO_THROW(validateRig(rig, "rig 'arm'"));
  EXPECT_EQ(errorOf([&] { renameHandle(rig, 1, "spine"); }),
            "rig 'arm': cannot rename 'arm_upper.L' to 'spine': another handle has that name");
  EXPECT_EQ(errorOf([&] { renameHandle(rig, 1, ""); }), "rig 'arm': handle 1 'arm_upper.L': new name is empty");
  EXPECT_EQ(errorOf([&] { renameHandle(rig, -1, "x"); }), "rig 'arm': no handle -1 (the rig has 9 handles)");
}

TEST(RigOps, ReparentRefusesCycles) {
  Rig rig = armRig();
  reparentHandle(rig, 3, 0);  // the hand straight onto the spine
  EXPECT_EQ(rig.handles[3].parent, 0);
  reparentHandle(rig, 3, -1);
  EXPECT_EQ(rig.handles[3].parent, -1);
  EXPECT_EQ(errorOf([&] { reparentHandle(rig, 1, 2); }),
            "rig 'arm': cannot parent 'upper_arm.L' to 'forearm.L': 'forearm.L' is a descendant of 'upper_arm.L' (that "
            "would make a cycle)");
  EXPECT_EQ(errorOf([&] { reparentHandle(rig, 1, 1); }),
            "rig 'arm': cannot parent 'upper_arm.L' to 'upper_arm.L': a handle cannot be its own parent");
  EXPECT_EQ(errorOf([&] { reparentHandle(rig, 1, 8); }), "rig 'arm': no parent handle 8 (the rig has 4 handles)");
  EXPECT_EQ(rig.handles[1].parent, 0) << "unchanged after a refusal";
  EXPECT_EQ(handleSubtree(rig, 0), (std::vector<int>{0, 1, 2}));
}

TEST(RigOps, MirrorAChainAndBackGivesTheOriginal) {
  Rig rig = armRig();
  const Rig original = rig;
  const std::vector<int> made = mirrorHandles(rig, 1, true);
  ASSERT_EQ(made.size(), 3u);
  ASSERT_EQ(rig.handles.size(), 7u);
  const RigHandle& upper = rig.handles[rig.find("upper_arm.R")];
  const RigHandle& fore = rig.handles[rig.find("forearm.R")];
  const RigHandle& hand = rig.handles[rig.find("hand.R")];
  EXPECT_EQ(upper.parent, 0) << "the centre spine is its own mirror";
  EXPECT_EQ(fore.parent, rig.find("upper_arm.R")) << "mirrored parents where they exist";
  EXPECT_EQ(hand.parent, rig.find("forearm.R"));
  EXPECT_EQ(upper.head, Eigen::Vector3f(-0.1f, 1.4f, 0.0f));
  EXPECT_EQ(fore.tail, Eigen::Vector3f(-0.65f, 1.2f, 0.02f));
  EXPECT_EQ(hand.type, HandleType::Point);
  EXPECT_FLOAT_EQ(fore.radius, 0.04f);
  EXPECT_FLOAT_EQ(fore.influence, 1.5f);
  EXPECT_EQ(fore.alpha, std::optional<float>(1.0f));
  EXPECT_EQ(mirrorOf(rig, rig.find("hand.R")), rig.find("hand.L"));

  // Move the right side, mirror it back: the left side follows; mirror again: the right
  // side is where it was. Reflecting twice gives back the same floats.
  rig.handles[rig.find("forearm.R")].tail = Eigen::Vector3f(-0.6f, 1.0f, 0.1f);
  mirrorHandles(rig, rig.find("upper_arm.R"), true);
  EXPECT_EQ(rig.handles[2].tail, Eigen::Vector3f(0.6f, 1.0f, 0.1f));
  EXPECT_EQ(rig.handles.size(), 7u) << "updates, does not duplicate";
  rig.handles[2].tail = original.handles[2].tail;
  mirrorHandles(rig, 1, true);
  mirrorHandles(rig, rig.find("upper_arm.R"), true);
  for (std::size_t i = 0; i < original.handles.size(); ++i) {
    EXPECT_TRUE(rig.handles[i].head.isApprox(original.handles[i].head, 1e-6f)) << original.handles[i].name;
    EXPECT_TRUE(rig.handles[i].tail.isApprox(original.handles[i].tail, 1e-6f)) << original.handles[i].name;
    EXPECT_EQ(rig.handles[i].parent, original.handles[i].parent);
  }
}

TEST(RigOps, MirrorAcrossAnotherPlaneAndFromTheCentre) {
  Rig rig = armRig();
  rig.symmetry.normal = Eigen::Vector3f(1, 0, 0);
  rig.symmetry.offset = 0.05f;   // the plane x = 0.05
  mirrorHandles(rig, 2, false);  // one handle: forearm.R appears, its parent is upper_arm.L's mirror... missing: the same parent
  const RigHandle& fore = rig.handles[rig.find("forearm.R")];
  EXPECT_TRUE(fore.head.isApprox(Eigen::Vector3f(-0.3f, 1.3f, -0.05f)));
  EXPECT_EQ(fore.parent, 1) << "no upper_arm.R yet: the same parent";
  // From the centre handle with descendants: the left side is copied; the centre stays.
  Rig both = armRig();
  mirrorHandles(both, 0, true);
  EXPECT_EQ(both.handles.size(), 7u);
  EXPECT_EQ(both.handles[0].head, Eigen::Vector3f(0, 1, 0));
  both.handles[both.find("hand.R")].head = both.handles[both.find("hand.R")].tail = Eigen::Vector3f(-1, 1, 0);
  mirrorHandles(both, 0, true);  // both sides selected: the left is copied onto the right again
  EXPECT_TRUE(both.handles[both.find("hand.R")].head.isApprox(Eigen::Vector3f(-0.72f, 1.17f, 0.03f)));
  // An explicitly paired handle mirrors onto its named counterpart and keeps its colour.
  Rig ears = armRig();
  RigHandle front = point("ear_front", {0.2f, 1.6f, 0.1f}, 0);
  front.mirror = "ear_back";
  RigHandle rear = point("ear_back", {0.0f, 0.0f, 0.0f}, 0);
  rear.mirror = "ear_front";
  rear.color = Eigen::Vector3f(0, 1, 0);
  ears.handles.push_back(front);
  ears.handles.push_back(rear);
  mirrorHandles(ears, 4, false);
  EXPECT_TRUE(ears.handles[5].head.isApprox(Eigen::Vector3f(-0.2f, 1.6f, 0.1f)));
  EXPECT_EQ(ears.handles[5].color, Eigen::Vector3f(0, 1, 0));
}

TEST(RigOps, AChainDrawnWithoutSidesIsNamedByTheSideItLiesOn) {
  Rig rig;
  rig.handles.push_back(bone("spine", {0, 1, 0}, {0, 1.5f, 0}, -1, 0.1f));
  rig.handles.push_back(bone("arm", {0.2f, 1.4f, 0}, {0.5f, 1.4f, 0}, 0, 0.05f));
  rig.handles.push_back(bone("hand", {0.5f, 1.4f, 0}, {0.6f, 1.4f, 0}, 1, 0.04f));
  rig.handles.push_back(bone("arm.R", {-0.2f, 1.4f, 0}, {-0.5f, 1.4f, 0}, 0, 0.05f));
  EXPECT_EQ(nameSidesByPosition(rig, 0, 0.01f), 2);
  EXPECT_EQ(rig.handles[0].name, "spine") << "on the plane: stays";
  EXPECT_EQ(rig.handles[1].name, "arm.001.L") << "arm.L would pair with the existing arm.R";
  EXPECT_EQ(rig.handles[2].name, "hand.L");
  EXPECT_EQ(rig.handles[3].name, "arm.R") << "a side already named stays";
  EXPECT_EQ(nameSidesByPosition(rig, 0, 0.01f), 0) << "named once";
  EXPECT_THROW(nameSidesByPosition(rig, 9, 0.01f), RigError);
  // Then mirroring copies them across.
  const std::vector<int> made = mirrorHandles(rig, 1, true);
  EXPECT_EQ(made.size(), 2u);
  EXPECT_GE(rig.find("hand.R"), 0);
}

TEST(RigOps, SidesNamesAndColours) {
  EXPECT_EQ(mirroredName("hand.L"), "hand.R");
  EXPECT_EQ(mirroredName("arm_l.002"), "arm_r.002");
  EXPECT_EQ(mirroredName("thigh-R"), "thigh-L");
  EXPECT_EQ(mirroredName("foot L"), "foot R");
  EXPECT_EQ(mirroredName("hand.L.001"), "hand.R.001");
  EXPECT_EQ(mirroredName("spine"), "");
  EXPECT_EQ(mirroredName(".L"), "");
  EXPECT_EQ(mirroredName("HALL"), "");
  EXPECT_EQ(sideOfName("arm_r"), HandleSide::Right);
  EXPECT_EQ(sideOfName("tail.001"), HandleSide::Centre);

  Rig rig = armRig();
  mirrorHandles(rig, 1, true);
  EXPECT_EQ(handleSide(rig, 0), HandleSide::Centre);
  EXPECT_EQ(handleSide(rig, 1), HandleSide::Left);
  EXPECT_EQ(handleSide(rig, rig.find("hand.R")), HandleSide::Right);
  EXPECT_EQ(handleColor(rig, 1), sideColor(HandleSide::Left));
  EXPECT_EQ(handleColor(rig, rig.find("hand.R")), sideColor(HandleSide::Right));
  EXPECT_EQ(handleColor(rig, 0), sideColor(HandleSide::Centre));
  EXPECT_NE(sideColor(HandleSide::Left), sideColor(HandleSide::Right));
  rig.handles[0].color = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
  EXPECT_EQ(handleColor(rig, 0), Eigen::Vector3f(0.1f, 0.2f, 0.3f));
  // An explicit pair without suffixes takes its side from the plane.
  RigHandle a = point("ear_front", {0.2f, 1.6f, 0.1f}, 0), b = point("ear_back", {-0.2f, 1.6f, 0.1f}, 0);
  a.mirror = "ear_back";
  rig.handles.push_back(a);
  rig.handles.push_back(b);
  EXPECT_EQ(handleSide(rig, int(rig.handles.size()) - 2), HandleSide::Left);
  EXPECT_EQ(handleSide(rig, int(rig.handles.size()) - 1), HandleSide::Right);
}

TEST(RigOps, WeightOptionsComeFromTheRigWhenSet) {
  Rig rig = armRig();
  WeightOptions defaults;
  defaults.alpha = 3.0f;
  EXPECT_FLOAT_EQ(weightOptionsFor(rig, defaults).alpha, 3.0f);
  rig.settings.alpha = 1.0f;
  rig.settings.distance = DistanceType::Topological;
  const WeightOptions options = weightOptionsFor(rig, defaults);
  EXPECT_FLOAT_EQ(options.alpha, 1.0f);
  EXPECT_EQ(options.distance, DistanceType::Topological);
  EXPECT_EQ(options.knnNeighbours, defaults.knnNeighbours);
}

}  // namespace
}  // namespace posemls
