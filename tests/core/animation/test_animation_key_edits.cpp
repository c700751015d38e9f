// Key edits on a clip: insert, delete, move, retime, fps, interpolation, copy/paste and
// keys from a pose, plus next / previous key navigation.

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "animation_fixtures.h"
#include "posemls/animation/animation.h"
#include "posemls/base/errors.h"
#include "test_handles.h"

namespace posemls {
namespace {

using namespace test::animation_fixtures;
using test::errorOf;

using Eigen::Quaternionf;
using Eigen::Vector2f;
using Eigen::Vector3f;

std::vector<double> framesOf(const std::vector<TranslationKey>& keys) {
  std::vector<double> out;
  for (const auto& k : keys) out.push_back(k.frame);
  return out;
}

TEST(Clip, InsertKeepsKeysSortedAndReplacesTheSameFrame) {
  Clip clip;
  insertKey(clip, "a", TranslationKey{10, Vector3f(1, 0, 0)});
  insertKey(clip, "a", TranslationKey{0, Vector3f(0, 0, 0)});
  insertKey(clip, "a", TranslationKey{5.5, Vector3f(2, 0, 0)});
  insertKey(clip, "a", TranslationKey{10 + 5e-7, Vector3f(7, 0, 0), Interpolation::Linear});
  const auto& keys = clip.tracks.at("a").translation;
  EXPECT_EQ(framesOf(keys), (std::vector<double>{0, 5.5, 10 + 5e-7}));
  EXPECT_EQ(keys[2].value, Vector3f(7, 0, 0));
  EXPECT_EQ(keys[2].interpolation, Interpolation::Linear);
  // Rotations are normalised on insertion.
  insertKey(clip, "a", RotationKey{0, Quaternionf(2, 0, 0, 0)});
  EXPECT_EQ(clip.tracks.at("a").rotation[0].value.coeffs(), Quaternionf::Identity().coeffs());
  EXPECT_TRUE(hasKey(clip, {"a", Channel::Rotation, 0}));
  EXPECT_FALSE(hasKey(clip, {"a", Channel::Scale, 0}));
  EXPECT_EQ(clip.tracks.at("a").keyCount(Channel::Translation), 3u);
}

TEST(Clip, DeleteKeysRemovesThemAndEmptyTracks) {
  Clip clip = clipWith(Interpolation::Bezier);
  insertKey(clip, "b", ScaleKey{3, Vector2f(2, 2)});
  const std::size_t before = allKeys(clip).size();
  EXPECT_EQ(deleteKeys(clip, {{"upper", Channel::Translation, 7.5},
                              {"b", Channel::Scale, 3},
                              {"upper", Channel::Rotation, 99},
                              {"nobody", Channel::Scale, 0}}),
            2u);
  EXPECT_EQ(allKeys(clip).size(), before - 2);
  EXPECT_FALSE(clip.tracks.contains("b"));
  EXPECT_EQ(framesOf(clip.tracks.at("upper").translation), (std::vector<double>{0, 20, 31.25}));
  EXPECT_EQ(clip.tracks.at("upper").rotation.size(), 4u);
}

TEST(Clip, MoveKeyKeepsOrderAndReplacesAKeyItLandsOn) {
  Clip clip = clipWith(Interpolation::Bezier);
  const Vector3f moved = clip.tracks.at("upper").translation[0].value;
  const KeyId id = moveKey(clip, {"upper", Channel::Translation, 0}, 25);
  EXPECT_EQ(id, (KeyId{"upper", Channel::Translation, 25}));
  EXPECT_EQ(framesOf(clip.tracks.at("upper").translation), (std::vector<double>{7.5, 20, 25, 31.25}));
  moveKey(clip, id, 20);  // onto the key at 20: replaces it
  const auto& keys = clip.tracks.at("upper").translation;
  EXPECT_EQ(framesOf(keys), (std::vector<double>{7.5, 20, 31.25}));
  EXPECT_EQ(keys[1].value, moved);
  EXPECT_EQ(clip.tracks.at("upper").rotation.size(), 4u);  // other channels untouched
  EXPECT_EQ(errorOf([&] {
              moveKey(clip, {"upper", Channel::Translation, 3}, 4);
            }),
            "clip 'test': track 'upper': translation key: no key at frame 3");
}

TEST(Clip, MoveKeysTogetherAsOneDrag) {
  Clip clip;
  clip.name = "drag";
  for (double f : {0.0, 10.0, 20.0}) insertKey(clip, "a", TranslationKey{f, Vector3f(static_cast<float>(f), 0, 0)});
  // Moving 0 and 10 by +10: the key from 0 must not replace the moving key at 10; the one
  // from 10 replaces the unmoved key at 20.
  const auto ids = moveKeys(clip, {{"a", Channel::Translation, 0}, {"a", Channel::Translation, 10}}, 10);
  EXPECT_EQ(ids.size(), 2u);
  const auto& keys = clip.tracks.at("a").translation;
  EXPECT_EQ(framesOf(keys), (std::vector<double>{10, 20}));
  EXPECT_EQ(keys[0].value.x(), 0.0f);
  EXPECT_EQ(keys[1].value.x(), 10.0f);
}

TEST(Clip, RetimeScalesAboutTheStartFrame) {
  Clip clip = clipWith(Interpolation::Bezier);
  clip.startFrame = 10;
  clip.endFrame = 30;
  const Clip original = clip;
  retimeClip(clip, 2.0);
  EXPECT_EQ(framesOf(clip.tracks.at("upper").translation), (std::vector<double>{-10, 5, 30, 52.5}));
  EXPECT_DOUBLE_EQ(clip.endFrame, 50);
  EXPECT_DOUBLE_EQ(clip.startFrame, 10);
  // The curve is stretched: frame 10 + 2 (f - 10) now shows what frame f showed.
  const Rig rig = armRig();
  for (double f : {3.0, 12.0, 25.0})
    EXPECT_LT(
        (sampleClip(clip, rig, 10 + 2 * (f - 10)).locals[0].translation - sampleClip(original, rig, f).locals[0].translation)
            .norm(),
        1e-5f)
        << f;
  // Squeezing keys together merges them.
  retimeClip(clip, 1e-9);
  EXPECT_EQ(clip.tracks.at("upper").translation.size(), 1u);
  EXPECT_EQ(errorOf([&] { retimeClip(clip, 0); }), "clip 'test': retime factor must be positive, got 0");
}

TEST(Clip, SetFpsKeepsTimesOrFrames) {
  Clip clip = clipWith(Interpolation::Bezier);
  const Rig rig = armRig();
  const Clip original = clip;
  setClipFps(clip, 60);  // keep times: frames double
  EXPECT_DOUBLE_EQ(clip.fps, 60);
  EXPECT_DOUBLE_EQ(clip.endFrame, 120);
  for (double seconds : {0.1, 0.5, 0.9})
    EXPECT_LT((sampleClipAtTime(clip, rig, seconds).locals[0].translation -
               sampleClipAtTime(original, rig, seconds).locals[0].translation)
                  .norm(),
              1e-5f)
        << seconds;
  Clip frames = original;
  setClipFps(frames, 15, false);
  EXPECT_EQ(framesOf(frames.tracks.at("upper").translation), framesOf(original.tracks.at("upper").translation));
  EXPECT_DOUBLE_EQ(frames.duration(), 4.0);
  EXPECT_EQ(errorOf([&] { setClipFps(clip, -1); }), "clip 'test': fps must be from 0.1 to 1000, got -1");
}

TEST(Clip, SetInterpolationOfSelectedKeys) {
  Clip clip = clipWith(Interpolation::Bezier);
  EXPECT_EQ(setInterpolation(clip, keysInRange(clip, 7.5, 20), Interpolation::Constant), 6u);
  const auto& keys = clip.tracks.at("upper").rotation;
  EXPECT_EQ(keys[0].interpolation, Interpolation::Bezier);
  EXPECT_EQ(keys[1].interpolation, Interpolation::Constant);
  EXPECT_EQ(keys[2].interpolation, Interpolation::Constant);
  EXPECT_TRUE(sameRotationExactly(sampleChannel(keys, 15), keys[1].value));
}

TEST(Clip, CopyAndPasteKeysWithAnOffset) {
  Clip clip = clipWith(Interpolation::Linear);
  const KeyClipboard copied = copyKeys(clip, keysInRange(clip, 0, 8));
  EXPECT_FALSE(copied.empty());
  EXPECT_DOUBLE_EQ(copied.firstFrame(), 0);
  Clip target;
  target.name = "target";
  insertKey(target, "upper", TranslationKey{100, Vector3f(9, 9, 9)});
  pasteKeys(target, copied, 100 - copied.firstFrame());
  const HandleTrack& pasted = target.tracks.at("upper");
  EXPECT_EQ(framesOf(pasted.translation), (std::vector<double>{100, 107.5}));
  EXPECT_EQ(pasted.translation[0].value, clip.tracks.at("upper").translation[0].value);  // replaced
  EXPECT_EQ(pasted.rotation.size(), 2u);
  EXPECT_EQ(pasted.scale[1].interpolation, Interpolation::Linear);
  for (double f : {0.0, 3.0, 7.5})
    EXPECT_EQ(sampleTrack(pasted, f + 100).translation, sampleTrack(clip.tracks.at("upper"), f).translation);
}

TEST(Clip, InsertPoseKeysFromAPose) {
  const Rig rig = armRig();
  Pose pose = Pose::rest(rig.handles.size());
  pose.locals[0].rotation = aboutZ(0.3f);
  pose.locals[1].translation = Vector3f(0, 0.1f, 0);
  pose.locals[1].scale = Vector2f(1.5f, 0.5f);
  Clip clip;
  clip.name = "posed";
  insertPoseKeys(clip, rig, pose, 12, {"upper", "forearm"});
  EXPECT_FALSE(clip.tracks.contains("tip"));
  const Pose sampled = sampleClip(clip, rig, 12);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(sampled.locals[i].translation, pose.locals[i].translation) << i;
    EXPECT_EQ(sampled.locals[i].scale, pose.locals[i].scale) << i;
    EXPECT_TRUE(sameRotationExactly(sampled.locals[i].rotation, pose.locals[i].rotation)) << i;
  }
  // Only the rotation channel, every handle, linear.
  insertPoseKeys(clip, rig, Pose::rest(3), 24, {}, ChannelSet::only(Channel::Rotation), Interpolation::Linear);
  EXPECT_EQ(clip.tracks.at("tip").rotation.size(), 1u);
  EXPECT_TRUE(clip.tracks.at("tip").translation.empty());
  EXPECT_EQ(clip.tracks.at("upper").rotation[1].interpolation, Interpolation::Linear);
  EXPECT_EQ(errorOf([&] { insertPoseKeys(clip, rig, pose, 1, {"elbow"}); }), "handle 'elbow': not in the rig 'arm'");
  EXPECT_EQ(errorOf([&] { insertPoseKeys(clip, rig, Pose::rest(2), 1); }), "pose has 2 transforms for a rig of 3 handles");
}

TEST(Clip, NextAndPreviousKeyFrameAcrossChannelsAndTracks) {
  Clip clip;
  clip.name = "nav";
  insertKey(clip, "a", TranslationKey{0, Vector3f::Zero()});
  insertKey(clip, "a", RotationKey{12, Quaternionf::Identity()});
  insertKey(clip, "b", ScaleKey{5.5, Vector2f(2, 2)});
  insertKey(clip, "b", TranslationKey{30, Vector3f::Ones()});
  EXPECT_EQ(nextKeyFrame(clip, 0), 5.5);
  EXPECT_EQ(nextKeyFrame(clip, 5.5 - 1e-7), 12);  // a key within kFrameEpsilon is "here", not next
  EXPECT_EQ(nextKeyFrame(clip, -3), 0);
  EXPECT_EQ(nextKeyFrame(clip, 30), std::nullopt);
  EXPECT_EQ(previousKeyFrame(clip, 30), 12);
  EXPECT_EQ(previousKeyFrame(clip, 0), std::nullopt);
  EXPECT_EQ(previousKeyFrame(clip, 100), 30);
  // Only the named tracks; unknown names are skipped.
  EXPECT_EQ(nextKeyFrame(clip, 0, {"a"}), 12);
  EXPECT_EQ(nextKeyFrame(clip, 12, {"a", "nobody"}), std::nullopt);
  EXPECT_EQ(previousKeyFrame(clip, 12, {"b"}), 5.5);
  EXPECT_EQ(nextKeyFrame(clip, 0, {"nobody"}), std::nullopt);
  EXPECT_EQ(nextKeyFrame(clip, std::nan("")), std::nullopt);
  EXPECT_EQ(nextKeyFrame(Clip{}, 0), std::nullopt);
}

}  // namespace
}  // namespace posemls
