// Auto key (core/animation/auto_key.h): which handles a pose change touched, and the keys
// it writes at the current frame; the one implementation the window's document calls.

#include <gtest/gtest.h>

#include "animation_fixtures.h"
#include "posemls/animation/auto_key.h"
#include "posemls/base/errors.h"

namespace posemls {
namespace {

using namespace test::animation_fixtures;

std::vector<double> framesOf(const Clip& clip, const std::string& handle, Channel channel) {
  std::vector<double> out;
  for (const KeyId& key : allKeys(clip))
    if (key.handle == handle && key.channel == channel) out.push_back(key.frame);
  return out;
}

TEST(AutoKey, KeysOnlyTheHandlesThatChangedWithTheNewValues) {
  const Rig rig = armRig();
  Clip clip;
  insertKey(clip, "upper", TranslationKey{0, Vector3f::Zero()});
  insertKey(clip, "upper", TranslationKey{20, Vector3f(1, 0, 0)});
  const Clip original = clip;
  const Pose before = Pose::rest(rig.handles.size());
  Pose after = before;
  after.locals[1].translation = Vector3f(0, 3, 0);
  after.locals[1].rotation = aboutZ(0.5f);

  EXPECT_EQ(changedHandles(rig, before, after), std::vector<std::string>{"forearm"});
  EXPECT_TRUE(autoKey(clip, rig, before, before, 7).empty());
  EXPECT_TRUE(clipsEqual(clip, original)) << "nothing changed, nothing keyed";

  EXPECT_EQ(autoKey(clip, rig, before, after, 7), std::vector<std::string>{"forearm"});
  EXPECT_EQ(framesOf(clip, "forearm", Channel::Translation), (std::vector<double>{7}));
  EXPECT_EQ(framesOf(clip, "forearm", Channel::Rotation), (std::vector<double>{7}));
  EXPECT_EQ(framesOf(clip, "forearm", Channel::Scale), (std::vector<double>{7})) << "every channel of a changed handle";
  EXPECT_EQ(framesOf(clip, "upper", Channel::Translation), (std::vector<double>{0, 20})) << "upper did not change";
  EXPECT_TRUE(sampleClip(clip, rig, 7).locals[1].rotation.isApprox(after.locals[1].rotation));
  EXPECT_EQ(sampleClip(clip, rig, 7).locals[1].translation, after.locals[1].translation);
}

TEST(AutoKey, APoseThatDoesNotFitTheRigIsRefused) {
  const Rig rig = armRig();
  Clip clip;
  EXPECT_THROW(changedHandles(rig, Pose::rest(rig.handles.size()), Pose::rest(5)), SolveError);
  EXPECT_THROW(autoKey(clip, rig, Pose::rest(2), Pose::rest(rig.handles.size()), 1), SolveError);
  EXPECT_TRUE(clip.tracks.empty());
}

}  // namespace
}  // namespace posemls
