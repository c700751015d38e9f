#include "timeline/clip_editor.h"

#include <utility>

#include "document/snapshot_command.h"

namespace posemls::ui {

UndoStackClipEditor::UndoStackClipEditor(QUndoStack* stack, std::function<const Clip*()> current,
                                         std::function<void(const Clip&)> apply,
                                         std::function<void(const Clip*)> preview)
    : stack_(stack), current_(std::move(current)), apply_(std::move(apply)), preview_(std::move(preview)) {}

void UndoStackClipEditor::applyClipEdit(const Clip& after, const QString& undoText, bool mergeable) {
  const Clip* before = current_ ? current_() : nullptr;
  if (!before || !stack_) return;
  cancelClipEdit();  // the preview, if any, ends here
  if (clipsEqual(*before, after)) return;
  stack_->push(new commands::ClipCommand(*before, after, apply_, undoText,
                                        mergeable ? commands::kTimelineFieldMerge : commands::kNoMerge,
                                        commands::Pushed::ApplyOnPush));
}

void UndoStackClipEditor::previewClipEdit(const Clip& preview) {
  if (preview_) preview_(&preview);
}

void UndoStackClipEditor::cancelClipEdit() {
  if (preview_) preview_(nullptr);
}

}  // namespace posemls::ui
