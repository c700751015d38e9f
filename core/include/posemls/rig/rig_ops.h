#pragma once
// Editing a rig: add, remove, rename, reparent and mirror handles, and the deformer
// options a rig asks for. Fitting a template rig to a mesh is in rig_fit.h (included).
//
// Every operation leaves a valid rig valid, or throws RigError naming the rig and the
// handle and changes nothing: "rig 'human': cannot parent 'spine' to 'hand.L': 'hand.L'
// is a descendant of 'spine'".

#include <optional>
#include <string>
#include <vector>

#include "posemls/mls/weights.h"
#include "posemls/rig/rig.h"
#include "posemls/rig/rig_fit.h"

namespace posemls {

/// `wanted` if no handle of `rig` has that name, else Blender's next free duplicate:
/// "bone" -> "bone.001", "bone.002", ...; a name that already ends in ".NNN" counts on
/// from its stem ("bone.001" -> "bone.002"). An empty `wanted` means "bone".
std::string uniqueHandleName(const Rig& rig, const std::string& wanted);

/// Appends `handle` (its name made unique by uniqueHandleName(), its parent an index into
/// the rig or -1) and returns its index. Throws RigError if the handle is invalid (see
/// validateRig: a bad radius, parent out of range, a mirror that does not exist, ...).
int addHandle(Rig& rig, RigHandle handle);

/// Removes handle `index`. Its children are reparented to its parent (roots become
/// roots), later indices shift down by one, and mirror fields naming it are cleared.
/// Throws RigError if `index` is out of range.
void removeHandle(Rig& rig, int index);

/// Renames handle `index` to `name`. Parent links (indices) are kept, and every `mirror`
/// field that named the old name names the new one. Throws RigError if `index` is out of
/// range or `name` is empty or taken by another handle.
void renameHandle(Rig& rig, int index, const std::string& name);

/// Makes `parent` (an index, or -1 for none) the parent of handle `index`. Throws
/// RigError if either index is out of range or the link would make a cycle (`parent` is
/// `index` itself or one of its descendants).
void reparentHandle(Rig& rig, int index, int parent);

/// Handle `index` and all its descendants, parents before children. Throws RigError if
/// `index` is out of range.
std::vector<int> handleSubtree(const Rig& rig, int index);

/// The name handle `index`'s counterpart has or would get: its explicit `mirror`, else
/// mirroredName() of its name (empty for a centre handle).
std::string counterpartName(const Rig& rig, int index);

/// Mirrors handle `index` (and, with `withDescendants`, its whole subtree) across the
/// rig's symmetry plane onto the other side: each side handle's counterpart (by
/// counterpartName(); "hand.L" -> "hand.R") is created if missing or updated if present,
/// getting the reflected head and tail, the type, radius and weight settings, and as
/// parent the counterpart of the source's parent where there is one (else the same
/// parent, e.g. a centre spine). The counterpart keeps its own colour. Centre handles
/// (no side suffix, no mirror) are left as they are. When the subtree holds both a
/// handle and its counterpart, only the side of handle `index` is copied (the left side
/// for a centre `index`). New handles are appended. Returns the counterparts' indices,
/// parents first. Throws RigError if `index` is out of range.
std::vector<int> mirrorHandles(Rig& rig, int index, bool withDescendants);

/// Gives each handle of `index`'s subtree whose name says no side (and that pairs with no
/// handle), lying more than `margin` off the symmetry plane, its side's suffix: "arm" on
/// the left becomes "arm.L" (a name taken gets a number, "arm.001.L"). So Mirror Chain
/// works on a chain drawn by hand. Returns how many were renamed; throws RigError if
/// `index` is out of range.
int nameSidesByPosition(Rig& rig, int index, float margin);

/// The character's symmetry plane read from the mesh's structure (shape/: the plane
/// through its body with normal toward its left), or nullopt when the mesh shows no
/// structure (a ball, a sheet).
std::optional<SymmetryPlane> characterSymmetry(const Mesh& mesh);

/// `defaults` with the rig's own settings (RigSettings: alpha, distance) applied where set.
WeightOptions weightOptionsFor(const Rig& rig, WeightOptions defaults = {});

}  // namespace posemls
