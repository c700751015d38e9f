#pragma once
// A change of the deformation options (mode, distance, alpha): value snapshots.

#include <QUndoCommand>

#include "commands/command_ids.h"
#include "document.h"

namespace posemls::ui::commands {

class OptionsCommand : public QUndoCommand {
 public:
  /// From `before` to `after`; the document already shows `after` when pushed, so the
  /// first redo() does nothing. Commands with the same `mergeKey` >= 0 in a row merge.
  OptionsCommand(Document& document, DeformOptions before, DeformOptions after, const QString& text, int mergeKey = kNoMerge);

  void undo() override;
  void redo() override;
  int id() const override { return kOptionsCommand; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  Document& document_;
  DeformOptions before_;
  DeformOptions after_;
  int mergeKey_;
  bool pushed_ = false;
};

}  // namespace posemls::ui::commands
