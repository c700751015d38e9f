// The clip edits behind the timeline: the undo command's merging, the undo-stack editor,
// and the insert-key and auto-key helpers that build clips from a pose.

#include <gtest/gtest.h>

#include <QStringList>
#include <QUndoStack>
#include <vector>

#include "document/snapshot_command.h"
#include "posemls/animation/animation.h"
#include "posemls/base/errors.h"
#include "posemls/rig/pose.h"
#include "posemls/rig/rig.h"
#include "timeline/clip_editor.h"
#include "timeline/timeline_keying.h"
#include "timeline_fixture.h"

namespace posemls::ui {
namespace {

using Eigen::Quaternionf;
using Eigen::Vector3f;
using test::framesOf;
using test::testClip;
using test::testRig;
using test::Timeline;

/// A timeline clip edit as UndoStackClipEditor pushes it: applied by the push.
commands::ClipCommand* clipEdit(const Clip& before, const Clip& after, const commands::ClipCommand::Apply& apply,
                                const QString& text, bool mergeable = false) {
  return new commands::ClipCommand(before, after, apply, text,
                                   mergeable ? commands::kTimelineFieldMerge : commands::kNoMerge,
                                   commands::Pushed::ApplyOnPush);
}

// ---- the undo command -----------------------------------------------------------------------

TEST_F(Timeline, MergesMergeableEditsOfTheSameTextAndDropsNoOps) {
  Clip clip = testClip();
  const Clip a = clip;
  Clip b = a;
  b.fps = 24;
  Clip c = a;
  c.fps = 25;
  const auto apply = [&clip](const Clip& to) { clip = to; };
  QUndoStack stack;
  stack.push(clipEdit(a, b, apply, "Set frame rate", true));
  stack.push(clipEdit(b, c, apply, "Set frame rate", true));
  EXPECT_EQ(stack.count(), 1) << "successive steps merge";
  EXPECT_TRUE(clipsEqual(clip, c));
  stack.undo();
  EXPECT_TRUE(clipsEqual(clip, a));
  stack.redo();
  EXPECT_TRUE(clipsEqual(clip, c));
  stack.push(clipEdit(c, a, apply, "Set frame rate", true));
  EXPECT_EQ(stack.count(), 0) << "back where it started: the merged step is dropped";
  EXPECT_TRUE(clipsEqual(clip, a));

  stack.push(clipEdit(a, b, apply, "Set frame rate", true));
  stack.push(clipEdit(b, c, apply, "Set start frame", true));
  stack.push(clipEdit(c, b, apply, "Move keys"));
  stack.push(clipEdit(b, c, apply, "Move keys"));
  EXPECT_EQ(stack.count(), 4) << "other texts and non-mergeable edits stay apart";
  while (stack.canUndo()) stack.undo();
  EXPECT_TRUE(clipsEqual(clip, a));
}

TEST_F(Timeline, UndoStackEditorPushesOnlyRealChanges) {
  Clip clip = testClip();
  QUndoStack stack;
  UndoStackClipEditor editor(&stack, [&] { return &clip; }, [&](const Clip& to) { clip = to; });
  editor.applyClipEdit(clip, "Nothing", false);
  EXPECT_EQ(stack.count(), 0);
  Clip after = clip;
  after.loop = true;
  editor.applyClipEdit(after, "Loop playback", false);
  EXPECT_EQ(stack.count(), 1);
  EXPECT_TRUE(clip.loop);
}

// ---- keying helpers -------------------------------------------------------------------------

TEST_F(Timeline, InsertKeyAndAutoKeyFromAPose) {
  const Rig rig = testRig();
  const Clip clip = testClip();
  Pose before = Pose::rest(rig.handles.size());
  Pose after = before;
  after.locals[1].translation = Vector3f(0, 3, 0);
  after.locals[1].rotation = Quaternionf(Eigen::AngleAxisf(0.5f, Vector3f::UnitX()));

  EXPECT_EQ(changedHandles(rig, before, after), QStringList{"leg"});
  EXPECT_FALSE(autoKeyedClip(clip, rig, before, before, 7).has_value());
  const auto keyed = autoKeyedClip(clip, rig, before, after, 7);
  ASSERT_TRUE(keyed.has_value());
  EXPECT_EQ(framesOf(*keyed, "leg", Channel::Translation), (std::vector<double>{5, 7, 15}));
  EXPECT_EQ(framesOf(*keyed, "leg", Channel::Rotation), (std::vector<double>{7}));
  EXPECT_EQ(framesOf(*keyed, "arm", Channel::Translation), framesOf(clip, "arm", Channel::Translation));
  EXPECT_TRUE(sampleClip(*keyed, rig, 7).locals[1].rotation.isApprox(after.locals[1].rotation));

  const Clip all = clipWithPoseKeys(clip, rig, after, 12, {});
  EXPECT_EQ(framesOf(all, "arm", Channel::Scale), (std::vector<double>{0, 10, 12, 20}));
  EXPECT_EQ(framesOf(all, "leg", Channel::Scale), (std::vector<double>{12}));
  EXPECT_THROW(clipWithPoseKeys(clip, rig, after, 12, {"elbow"}), RigError);
  EXPECT_THROW(changedHandles(rig, before, Pose::rest(5)), SolveError);
}

}  // namespace
}  // namespace posemls::ui
