#pragma once
// One undoable edit of an animation clip: before and after snapshots, and the function
// that puts a clip in place (the integrator's: e.g. the document's setClip).

#include <QString>
#include <QUndoCommand>
#include <functional>

#include "posemls/animation.h"

namespace posemls::ui {

/// The QUndoCommand::id() of mergeable TimelineClipCommands. (To move into the command
/// ids header with the other commands' ids when the timeline is wired in.)
inline constexpr int kTimelineClipCommandId = 0x7101;

/// A clip edit made on the timeline (move, delete, paste, interpolation, range, keys).
/// redo() applies `after`, undo() applies `before`. A mergeable command merges with the
/// next mergeable one of the same text (successive spin-box steps, a drag pushed in
/// pieces) into one undo step that goes from the first `before` to the last `after`;
/// a merge that ends where it started makes the command obsolete (dropped by the stack).
class TimelineClipCommand : public QUndoCommand {
 public:
  /// Puts a clip in place. It should not throw; if it does, the command logs the message
  /// with qWarning (Qt does not carry exceptions through the undo stack).
  using ApplyClip = std::function<void(const Clip&)>;

  /// An edit from `before` to `after`, shown in the undo history as `text`.
  TimelineClipCommand(Clip before, Clip after, ApplyClip apply, const QString& text, bool mergeable = false,
                      QUndoCommand* parent = nullptr);

  void undo() override;
  void redo() override;
  /// kTimelineClipCommandId when mergeable, otherwise -1 (never merged).
  int id() const override;
  /// Takes `other`'s after snapshot when it is a mergeable TimelineClipCommand of the same text.
  bool mergeWith(const QUndoCommand* other) override;

  /// The clip before the edit.
  const Clip& before() const { return before_; }
  /// The clip after the edit.
  const Clip& after() const { return after_; }

 private:
  void apply(const Clip& clip) const;

  Clip before_;
  Clip after_;
  ApplyClip apply_;
  bool mergeable_;
};

}  // namespace posemls::ui
