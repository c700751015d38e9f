#pragma once
// The ids of the undo commands that merge (QUndoCommand::id()): one list, so no two
// command types share an id.

namespace posemls::ui::commands {

enum CommandId : int {
  kPoseCommand = 1,
  kRigCommand = 2,
  kOptionsCommand = 3,
  kClipCommand = 4,
};

/// A merge key that never merges.
inline constexpr int kNoMerge = -1;

}  // namespace posemls::ui::commands
