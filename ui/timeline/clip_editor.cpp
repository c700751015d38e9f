#include "timeline/clip_editor.h"

#include "document/command_ids.h"
#include "document/document.h"

namespace posemls::ui {

void DocumentClipEditor::applyClipEdit(const Clip& after, const QString& undoText, bool mergeable) {
  if (!document_.project()) return;
  document_.replaceClip(after, undoText, mergeable ? commands::kTimelineFieldMerge : commands::kNoMerge);
}

void DocumentClipEditor::previewClipEdit(const Clip& preview) {
  if (document_.project()) document_.previewClip(preview);
}

void DocumentClipEditor::cancelClipEdit() {
  if (document_.project()) document_.endClipPreview();
}

}  // namespace posemls::ui
