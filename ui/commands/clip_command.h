#pragma once
// A replacement of the active clip (keys, range, rate): value snapshots.

#include <QUndoCommand>

#include "commands/command_ids.h"
#include "document.h"

namespace posemls::ui::commands {

class ClipCommand : public QUndoCommand {
 public:
  /// From `before` to `after`; the document already shows `after` when pushed, so the
  /// first redo() does nothing. Commands with the same `mergeKey` >= 0 in a row merge.
  ClipCommand(Document& document, Clip before, Clip after, const QString& text, int mergeKey = kNoMerge);

  void undo() override;
  void redo() override;
  int id() const override { return kClipCommand; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  Document& document_;
  Clip before_;
  Clip after_;
  int mergeKey_;
  bool pushed_ = false;
};

}  // namespace posemls::ui::commands
