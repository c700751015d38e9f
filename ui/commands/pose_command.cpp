#include "commands/pose_command.h"

#include <utility>

namespace posemls::ui::commands {

PoseCommand::PoseCommand(Document& document, PoseState before, PoseState after, const QString& text, int mergeKey)
    : QUndoCommand(text), document_(document), before_(std::move(before)), after_(std::move(after)), mergeKey_(mergeKey) {}

void PoseCommand::undo() { document_.restorePoseState(before_); }

void PoseCommand::redo() {
  if (!pushed_) {
    pushed_ = true;  // the document shows the new state already
    return;
  }
  document_.restorePoseState(after_);
}

bool PoseCommand::mergeWith(const QUndoCommand* other) {
  const auto* next = dynamic_cast<const PoseCommand*>(other);
  if (!next || mergeKey_ == kNoMerge || next->mergeKey_ != mergeKey_) return false;
  after_ = next->after_;
  return true;
}

}  // namespace posemls::ui::commands
