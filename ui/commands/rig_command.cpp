#include "commands/rig_command.h"

#include <utility>

namespace posemls::ui::commands {

RigCommand::RigCommand(Document& document, RigState before, RigState after, const QString& text, int mergeKey)
    : QUndoCommand(text), document_(document), before_(std::move(before)), after_(std::move(after)), mergeKey_(mergeKey) {}

void RigCommand::undo() { document_.restoreRigState(before_); }

void RigCommand::redo() {
  if (!pushed_) {
    pushed_ = true;  // the document shows the new state already
    return;
  }
  document_.restoreRigState(after_);
}

bool RigCommand::mergeWith(const QUndoCommand* other) {
  const auto* next = dynamic_cast<const RigCommand*>(other);
  if (!next || mergeKey_ == kNoMerge || next->mergeKey_ != mergeKey_) return false;
  after_ = next->after_;
  return true;
}

}  // namespace posemls::ui::commands
