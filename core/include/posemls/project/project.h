#pragma once
// A PoseMLS project: the mesh it poses (by reference), the rig, the deformation settings,
// the animation clips and what the GUI needs to reopen it as it was.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "posemls/animation/animation.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/rig.h"

namespace posemls {

/// Where the project's rest mesh comes from: a file beside the project, or the bundled figure.
struct MeshSource {
  bool builtinFigure = false;   ///< the figure core generates (no file)
  int figureResolution = 120;   ///< its marching-cubes resolution
  std::string path;             ///< a file, relative to the project's folder (or absolute)
  std::string contentHash;      ///< "fnv1a64:<16 hex digits>" of the file's bytes when saved
  std::size_t vertexCount = 0;  ///< when saved, to explain a mismatch
  /// The file's up axis: the project works in a +Y-up frame (the file's turned by
  /// rotationToYUp(upAxis)), so the camera, grid, views, templates and the glTF export
  /// all see a +Y-up character. The rig and the keys are stored in that working frame.
  UpAxis upAxis = UpAxis::PosY;
  /// The file's faces are wound inside-out and the project flips them on open.
  bool flipWinding = false;
};

/// What the viewport showed: restored on open.
struct ViewSettings {
  float yawDegrees = 30.0f, pitchDegrees = 15.0f, distance = 0.0f;  ///< distance 0: frame all
  Eigen::Vector3f target = Eigen::Vector3f::Zero();
  bool showHandles = true, wireframe = false, influence = false;
  /// Onion skin: the posed mesh `onionFrames` times `onionStep` frames before and after
  /// the current frame, drawn tinted and translucent (View menu).
  bool onionSkin = false;
  int onionFrames = 2;  ///< ghosts on each side, 1 to kMaxOnionFrames
  int onionStep = 1;    ///< frames between ghosts, 1 to kMaxOnionStep
  static constexpr int kMaxOnionFrames = 10;
  static constexpr int kMaxOnionStep = 100;
};

/// A mesh file's frame as a project reads it: its up axis and whether its faces are flipped.
struct MeshFrame {
  UpAxis upAxis = UpAxis::PosY;
  bool flipWinding = false;
};

struct Project {
  MeshSource mesh;
  Rig rig;
  DeformOptions deformation;
  std::vector<Clip> clips;  ///< at least one
  int activeClip = 0;
  double currentFrame = 0.0;
  ViewSettings view;

  Clip& clip() { return clips.at(std::size_t(activeClip)); }
  const Clip& clip() const { return clips.at(std::size_t(activeClip)); }
};

/// A new project posing `rig`, with no mesh yet and one empty clip ("action", 0 to 60 at
/// 30 fps). Its deformation starts from the rig's own settings (weightOptionsFor): from
/// then on the project's `deformation` is the one that counts (SCHEMA.md).
Project newProject(const Rig& rig);

/// A new project over `meshPath` (stored relative to `projectPath`'s folder) with `rig`
/// and one empty clip (0 to 60 at 30 fps). Hashes the mesh file. The mesh's up axis is
/// `up`, else the detected one; its faces are flipped if `flip`, else if it is inside-out
/// (detectMeshFrame). `rig` is given in the mesh file's frame (as fit-rig writes it) and
/// turned into the project's +Y-up working frame.
Project newProject(const std::filesystem::path& meshPath, const Rig& rig, const std::filesystem::path& projectPath,
                   std::optional<UpAxis> up = std::nullopt, std::optional<bool> flip = std::nullopt);

/// A new project over a rigged glTF / GLB file: its first skin as the rig and its
/// animations as the clips (importGltfSkin, in the working frame; the active clip the
/// first; one empty "action" clip when the file has none), the up axis and the flip as
/// newProject's. `notes` gets what the import left out. Throws MeshIoError for a file
/// without a skin or a broken one (import/gltf_skin.h).
Project newProjectFromSkin(const std::filesystem::path& meshPath, const std::filesystem::path& projectPath,
                           std::optional<UpAxis> up = std::nullopt, std::optional<bool> flip = std::nullopt,
                           std::vector<std::string>* notes = nullptr);

/// Reads a project file (not its mesh). Throws ProjectError naming the file and the field:
/// broken or truncated JSON, a missing or mistyped field, a newer version, a bad rig or clip.
Project loadProject(const std::filesystem::path& path);

/// Writes the project atomically: the previous file survives any failure.
void saveProject(const Project& project, const std::filesystem::path& path);

/// The project's rest mesh: the bundled figure, or its file resolved against the project's
/// folder. Throws ProjectError if the file is missing, or if its content changed since the
/// project was saved (a changed mesh is reported, never silently used) unless
/// `acceptChanged`; the message names the file and says what changed.
Mesh loadProjectMesh(const Project& project, const std::filesystem::path& projectPath, bool acceptChanged = false);

/// "fnv1a64:<hex>" of a file's bytes. Throws ProjectError if it cannot be read.
std::string fileContentHash(const std::filesystem::path& path);

}  // namespace posemls
