#include "commands/options_command.h"

#include <utility>

namespace posemls::ui::commands {

OptionsCommand::OptionsCommand(Document& document, DeformOptions before, DeformOptions after, const QString& text, int mergeKey)
    : QUndoCommand(text), document_(document), before_(std::move(before)), after_(std::move(after)), mergeKey_(mergeKey) {}

void OptionsCommand::undo() { document_.restoreOptions(before_); }

void OptionsCommand::redo() {
  if (!pushed_) {
    pushed_ = true;  // the document shows the new state already
    return;
  }
  document_.restoreOptions(after_);
}

bool OptionsCommand::mergeWith(const QUndoCommand* other) {
  const auto* next = dynamic_cast<const OptionsCommand*>(other);
  if (!next || mergeKey_ == kNoMerge || next->mergeKey_ != mergeKey_) return false;
  after_ = next->after_;
  return true;
}

}  // namespace posemls::ui::commands
