#include "timeline_clip_command.h"

#include <QtGlobal>
#include <exception>
#include <utility>

namespace posemls::ui {

TimelineClipCommand::TimelineClipCommand(Clip before, Clip after, ApplyClip apply, const QString& text,
                                         bool mergeable, QUndoCommand* parent)
    : QUndoCommand(text, parent),
      before_(std::move(before)),
      after_(std::move(after)),
      apply_(std::move(apply)),
      mergeable_(mergeable) {}

void TimelineClipCommand::undo() { apply(before_); }

void TimelineClipCommand::redo() { apply(after_); }

int TimelineClipCommand::id() const { return mergeable_ ? kTimelineClipCommandId : -1; }

bool TimelineClipCommand::mergeWith(const QUndoCommand* other) {
  const auto* next = dynamic_cast<const TimelineClipCommand*>(other);
  if (!next || !mergeable_ || !next->mergeable_ || next->text() != text()) return false;
  after_ = next->after_;
  setObsolete(clipsEqual(before_, after_));
  return true;
}

void TimelineClipCommand::apply(const Clip& clip) const {
  if (!apply_) return;
  try {
    apply_(clip);
  } catch (const std::exception& e) {
    qWarning("%s: %s", qUtf8Printable(text()), e.what());
  }
}

}  // namespace posemls::ui
