#pragma once
// The ids of the undo commands (QUndoCommand::id()), one per kind of snapshot, and the
// merge keys that are not a widget's own: one list, so no two kinds share an id.

namespace posemls::ui::commands {

enum CommandId : int {
  kPoseCommand = 1,
  kRigCommand = 2,
  kOptionsCommand = 3,
  kClipCommand = 4,
  kMeshFrameCommand = 5,
};

/// A merge key that never merges.
inline constexpr int kNoMerge = -1;
/// The merge key of the timeline's mergeable clip edits (spin-box steps): those of the
/// same text in a row merge.
inline constexpr int kTimelineFieldMerge = 4 << 24;
/// The merge key of a drag of an IK target or pole in the viewport.
inline constexpr int kIkDragMerge = (4 << 24) + 1;

}  // namespace posemls::ui::commands
