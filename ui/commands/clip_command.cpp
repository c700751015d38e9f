#include "commands/clip_command.h"

#include <utility>

namespace posemls::ui::commands {

ClipCommand::ClipCommand(Document& document, Clip before, Clip after, const QString& text, int mergeKey)
    : QUndoCommand(text), document_(document), before_(std::move(before)), after_(std::move(after)), mergeKey_(mergeKey) {}

void ClipCommand::undo() { document_.restoreClip(before_); }

void ClipCommand::redo() {
  if (!pushed_) {
    pushed_ = true;  // the document shows the new state already
    return;
  }
  document_.restoreClip(after_);
}

bool ClipCommand::mergeWith(const QUndoCommand* other) {
  const auto* next = dynamic_cast<const ClipCommand*>(other);
  if (!next || mergeKey_ == kNoMerge || next->mergeKey_ != mergeKey_) return false;
  after_ = next->after_;
  return true;
}

}  // namespace posemls::ui::commands
