#pragma once
// How the timeline asks for clip edits without owning the clip: an interface the
// integrator implements (or UndoStackClipEditor, which pushes ClipCommands).

#include <QString>
#include <QUndoStack>
#include <functional>

#include "posemls/animation/animation.h"

namespace posemls::ui {

/// Receives the timeline's clip edits. The timeline computes every edit with core
/// (moveKeys, deleteKeys, setInterpolation, pasteKeys, ...) and hands over the whole
/// clip after it; the editor makes it one undo step and puts it in place.
class ClipEditor {
 public:
  virtual ~ClipEditor() = default;

  /// Makes `after` the clip, as one undo step shown as `undoText`. `mergeable` edits of
  /// the same text in a row may merge into one step (spin-box steps).
  virtual void applyClipEdit(const Clip& after, const QString& undoText, bool mergeable) = 0;
  /// A drag in progress would make `preview` the clip: show it (e.g. re-evaluate the
  /// pose at the current frame from it) without an undo step, and without changing the
  /// clip the timeline shows (a refresh() during a drag cancels it). Default: nothing.
  virtual void previewClipEdit(const Clip& preview) {}
  /// The drag ended without an edit (or before applyClipEdit): show the clip again.
  /// Default: nothing.
  virtual void cancelClipEdit() {}
};

/// A ClipEditor over a QUndoStack: applyClipEdit pushes a commands::ClipCommand from the
/// current clip to `after` (nothing when they are equal) whose redo/undo call `apply`.
class UndoStackClipEditor final : public ClipEditor {
 public:
  /// `current` returns the clip as it is now (nullptr: none, edits are ignored); `apply`
  /// puts a clip in place; `preview`, when given, receives drag previews, and nullptr
  /// when a preview ends (with an edit, just before it is applied, or without). `stack` must outlive this editor.
  UndoStackClipEditor(QUndoStack* stack, std::function<const Clip*()> current, std::function<void(const Clip&)> apply,
                      std::function<void(const Clip*)> preview = {});

  void applyClipEdit(const Clip& after, const QString& undoText, bool mergeable) override;
  void previewClipEdit(const Clip& preview) override;
  void cancelClipEdit() override;

 private:
  QUndoStack* stack_;
  std::function<const Clip*()> current_;
  std::function<void(const Clip&)> apply_;
  std::function<void(const Clip*)> preview_;
};

}  // namespace posemls::ui
