// The clip edits behind the timeline and the graph editor: the undo command's merging, and
// the document's clip editor, through which every edit becomes one validated undo step.

#include <gtest/gtest.h>

#include <QUndoStack>
#include <vector>

#include "document/snapshot_command.h"
#include "posemls/animation/animation.h"
#include "posemls/base/errors.h"
#include "timeline/clip_editor.h"
#include "timeline_fixture.h"

namespace posemls::ui {
namespace {

using test::ClipDocument;
using test::framesOf;
using test::testClip;

/// A clip edit as the document pushes it: made first, then pushed (the push does not redo it).
void edit(QUndoStack& stack, Clip& clip, const Clip& after, const QString& text, bool mergeable = false) {
  const Clip before = clip;
  clip = after;
  stack.push(new commands::ClipCommand(
      before, after, [&clip](const Clip& to) { clip = to; }, text,
      mergeable ? commands::kTimelineFieldMerge : commands::kNoMerge));
}

// ---- the undo command -----------------------------------------------------------------------

TEST(ClipCommand, MergesMergeableEditsOfTheSameTextAndDropsNoOps) {
  Clip clip = testClip();
  const Clip a = clip;
  Clip b = a;
  b.fps = 24;
  Clip c = a;
  c.fps = 25;
  QUndoStack stack;
  edit(stack, clip, b, "Set frame rate", true);
  edit(stack, clip, c, "Set frame rate", true);
  EXPECT_EQ(stack.count(), 1) << "successive steps merge";
  EXPECT_TRUE(clipsEqual(clip, c));
  stack.undo();
  EXPECT_TRUE(clipsEqual(clip, a));
  stack.redo();
  EXPECT_TRUE(clipsEqual(clip, c));
  edit(stack, clip, a, "Set frame rate", true);
  EXPECT_EQ(stack.count(), 0) << "back where it started: the merged step is dropped";
  EXPECT_TRUE(clipsEqual(clip, a));

  edit(stack, clip, b, "Set frame rate", true);
  edit(stack, clip, c, "Set start frame", true);
  edit(stack, clip, b, "Move keys");
  edit(stack, clip, c, "Move keys");
  EXPECT_EQ(stack.count(), 4) << "other texts and non-mergeable edits stay apart";
  while (stack.canUndo()) stack.undo();
  EXPECT_TRUE(clipsEqual(clip, a));
}

// ---- the document's clip editor ---------------------------------------------------------------

TEST(DocumentClipEditor, PushesOnlyRealChangesAndRefusesAnInvalidClip) {
  ClipDocument doc;
  doc.editor.applyClipEdit(doc.clip(), "Nothing", false);
  EXPECT_EQ(doc.stack().count(), 0);
  Clip after = doc.clip();
  after.loop = true;
  doc.editor.applyClipEdit(after, "Loop playback", false);
  EXPECT_EQ(doc.stack().count(), 1);
  EXPECT_TRUE(doc.clip().loop);

  // The timeline's edits are validated as every other clip edit (validateClip).
  Clip broken = doc.clip();
  broken.fps = -3;
  EXPECT_THROW(doc.editor.applyClipEdit(broken, "Set frame rate", false), ProjectError);
  EXPECT_EQ(doc.stack().count(), 1);
  EXPECT_EQ(doc.clip().fps, 30.0) << "the document is unchanged";
  doc.stack().undo();
  EXPECT_TRUE(clipsEqual(doc.clip(), testClip()));
}

TEST(DocumentClipEditor, APreviewShowsItsPoseWithoutAnUndoStepAndEnds) {
  ClipDocument doc;
  doc.document.setCurrentFrame(10);
  const Pose committed = doc.document.pose();
  Clip preview = doc.clip();
  moveKeys(preview, {KeyId{"arm", Channel::Translation, 10}}, 3);  // arm's key from 10 to 13
  doc.editor.previewClipEdit(preview);
  ASSERT_NE(doc.document.clipPreview(), nullptr);
  EXPECT_TRUE(clipsEqual(*doc.document.clipPreview(), preview));
  EXPECT_EQ(doc.document.pose().locals[0].translation, sampleClip(preview, doc.document.rig(), 10).locals[0].translation)
      << "the pose is the preview's";
  EXPECT_NE(doc.document.pose().locals[0].translation, committed.locals[0].translation);
  EXPECT_TRUE(clipsEqual(doc.clip(), testClip())) << "the clip is not changed by a preview";
  EXPECT_EQ(doc.stack().count(), 0);
  doc.editor.cancelClipEdit();
  EXPECT_EQ(doc.document.clipPreview(), nullptr);
  EXPECT_EQ(doc.document.pose().locals[0].translation, committed.locals[0].translation);
  ASSERT_FALSE(doc.previews.empty());
  EXPECT_FALSE(doc.previews.back().has_value());
}

}  // namespace
}  // namespace posemls::ui
