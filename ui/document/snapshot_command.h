#pragma once
// Every undoable change of the document is one SnapshotCommand: the state before and
// after (value snapshots: a pose, a rig, the options, a clip) and the function that puts
// a state in place. One template for every kind, so undo, redo and merging behave alike.

#include <QString>
#include <QUndoCommand>
#include <QtGlobal>
#include <exception>
#include <functional>
#include <utility>

#include "document/command_ids.h"
#include "posemls/animation/animation.h"
#include "posemls/project/project.h"

namespace posemls::ui::commands {

/// Whether two snapshots are the same state (a merge that ends where it began is dropped).
/// Unknown types: never (the step stays).
template <class State>
bool sameSnapshot(const State&, const State&) {
  return false;
}
template <>
inline bool sameSnapshot<Clip>(const Clip& a, const Clip& b) {
  return clipsEqual(a, b);
}

template <class State, CommandId Kind>
class SnapshotCommand : public QUndoCommand {
 public:
  /// Puts a state in place. Qt does not carry exceptions through the undo stack: one that
  /// is thrown is logged with qWarning.
  using Apply = std::function<void(const State&)>;

  /// A change from `before` to `after`, already on screen (the document made it: the
  /// first redo() does nothing), shown in the undo history as `text`. Commands of one kind
  /// with the same `mergeKey` (>= 0) and text in a row merge into one step from the first
  /// `before` to the last `after`.
  SnapshotCommand(State before, State after, Apply apply, const QString& text, int mergeKey = kNoMerge)
      : QUndoCommand(text), before_(std::move(before)), after_(std::move(after)), apply_(std::move(apply)), mergeKey_(mergeKey) {}

  void undo() override { apply(before_); }
  void redo() override {
    if (std::exchange(skipRedo_, false)) return;  // the document shows `after` already
    apply(after_);
  }
  /// The kind's id when the command may merge, otherwise -1 (Qt then never merges it).
  int id() const override { return mergeKey_ == kNoMerge ? -1 : Kind; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* next = dynamic_cast<const SnapshotCommand*>(other);
    if (!next || mergeKey_ == kNoMerge || next->mergeKey_ != mergeKey_ || next->text() != text()) return false;
    after_ = next->after_;
    setObsolete(sameSnapshot(before_, after_));
    return true;
  }

  const State& before() const { return before_; }
  const State& after() const { return after_; }

 private:
  void apply(const State& state) const {
    if (!apply_) return;
    try {
      apply_(state);
    } catch (const std::exception& e) {
      qWarning("%s: %s", qUtf8Printable(text()), e.what());
    }
  }

  State before_;
  State after_;
  Apply apply_;
  int mergeKey_;
  bool skipRedo_ = true;
};

/// A clip edit (Document::replaceClip: the timeline's and graph editor's edits too).
using ClipCommand = SnapshotCommand<Clip, kClipCommand>;
using MeshFrameCommand = SnapshotCommand<MeshFrame, kMeshFrameCommand>;

}  // namespace posemls::ui::commands
