#pragma once
// A change of the pose (and of the clip, when auto keying keyed it): value snapshots.

#include <QUndoCommand>

#include "commands/command_ids.h"
#include "document.h"

namespace posemls::ui::commands {

class PoseCommand : public QUndoCommand {
 public:
  /// From `before` to `after`; the document already shows `after` when pushed, so the
  /// first redo() does nothing. Commands with the same `mergeKey` >= 0 in a row merge.
  PoseCommand(Document& document, PoseState before, PoseState after, const QString& text, int mergeKey = kNoMerge);

  void undo() override;
  void redo() override;
  int id() const override { return kPoseCommand; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  Document& document_;
  PoseState before_;
  PoseState after_;
  int mergeKey_;
  bool pushed_ = false;
};

}  // namespace posemls::ui::commands
