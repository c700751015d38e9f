#pragma once
// A change of the rig (with the pose and clips matched to it): value snapshots.

#include <QUndoCommand>

#include "commands/command_ids.h"
#include "document.h"

namespace posemls::ui::commands {

class RigCommand : public QUndoCommand {
 public:
  /// From `before` to `after`; the document already shows `after` when pushed, so the
  /// first redo() does nothing. Commands with the same `mergeKey` >= 0 in a row merge.
  RigCommand(Document& document, RigState before, RigState after, const QString& text, int mergeKey = kNoMerge);

  void undo() override;
  void redo() override;
  int id() const override { return kRigCommand; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  Document& document_;
  RigState before_;
  RigState after_;
  int mergeKey_;
  bool pushed_ = false;
};

}  // namespace posemls::ui::commands
