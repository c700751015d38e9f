#pragma once
// How the timeline and the graph editor ask for clip edits without owning the clip: an
// interface, implemented over the document by DocumentClipEditor, so that every clip
// edit is one of the document's undo steps (validated, auto key and IK included).

#include <QString>

#include "posemls/animation/animation.h"

namespace posemls::ui {

class Document;

/// Receives the timeline's clip edits. The timeline computes every edit with core
/// (moveKeys, deleteKeys, setInterpolation, pasteKeys, ...) and hands over the whole
/// clip after it; the editor makes it one undo step and puts it in place.
class ClipEditor {
 public:
  virtual ~ClipEditor() = default;

  /// Makes `after` the clip, as one undo step shown as `undoText` (none when nothing
  /// changes). `mergeable` edits of the same text in a row may merge into one step
  /// (spin-box steps). Throws posemls::Error for a clip that is not valid.
  virtual void applyClipEdit(const Clip& after, const QString& undoText, bool mergeable) = 0;
  /// A drag in progress would make `preview` the clip: show it (the pose at the current
  /// frame from it) without an undo step, and without changing the clip the timeline
  /// shows (a refresh() during a drag cancels it).
  virtual void previewClipEdit(const Clip& preview) = 0;
  /// The drag ended without an edit (or before applyClipEdit): show the clip again.
  virtual void cancelClipEdit() = 0;
};

/// The ClipEditor of the window: each call goes to the document's active clip
/// (Document::replaceClip, previewClip, endClipPreview). `document` must outlive it.
class DocumentClipEditor final : public ClipEditor {
 public:
  explicit DocumentClipEditor(Document& document) : document_(document) {}

  void applyClipEdit(const Clip& after, const QString& undoText, bool mergeable) override;
  void previewClipEdit(const Clip& preview) override;
  void cancelClipEdit() override;

 private:
  Document& document_;
};

}  // namespace posemls::ui
