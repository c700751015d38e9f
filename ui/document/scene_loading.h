#pragma once
// Reading a scene (a mesh file or a project with its mesh, the deformer, the mesh report)
// without touching the document, so that the window can do it on a worker thread and the
// document only installs the result (Document::installScene) on the GUI thread.

#include <QString>
#include <memory>
#include <optional>

#include "posemls/base/progress.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_report.h"
#include "posemls/mesh/vertex_normals.h"
#include "posemls/mls/deformer.h"
#include "posemls/project/project.h"

namespace posemls::ui {

/// What the view of a mesh needs besides the mesh, made where the mesh is read: on a
/// worker, the first touch of these buffers (page faults, dear on a virtual machine) and
/// the index build stay off the GUI thread (130 ms at 700k vertices otherwise).
struct DisplayBuffers {
  VertexNormals normalIndex;
  std::vector<Eigen::Vector3f> positions;   ///< the rest positions
  std::vector<Eigen::Vector3f> normals;     ///< their normals
  std::shared_ptr<const Mesh> proxySource;  ///< a copy of the mesh for the display proxy's build, or null

  /// Whether these were made for a mesh of `vertexCount` vertices.
  bool fit(std::size_t vertexCount) const { return positions.size() == vertexCount && normalIndex.vertexCount() == vertexCount; }
};

/// The display buffers of `mesh` (O(#V + #F), all cores for the normals); the proxy's
/// copy of the mesh only `withProxySource` (a reader does not know the proxy setting).
DisplayBuffers prepareDisplay(const Mesh& mesh, bool withProxySource = true);

/// Everything a document needs to show a newly opened file.
struct LoadedScene {
  Mesh mesh;                           ///< in the working frame
  std::unique_ptr<Project> project;    ///< never null
  std::shared_ptr<Deformer> deformer;  ///< null for an empty rig
  std::optional<MeshReport> report;    ///< the rest mesh's report, when made already
  DisplayBuffers display;              ///< the rest mesh's, when made already
  QString filePath;                    ///< the project file, empty for a mesh
  QString meshPath;                    ///< the mesh file, empty for the figure
  QString displayName;
  /// The character's forward in the working frame (shape analysis), when read already.
  std::optional<Eigen::Vector3f> forward;
  bool meshFile = false;  ///< a mesh file, not a project: the window may offer to flip it
  bool modified = false;  ///< differs from its file (a relinked mesh, say)
};

/// The direction `mesh` (in the working frame, +Y up) faces, level: its structure's
/// forward (shape/shape_analysis.h) with the up part removed; +Z when it has none.
Eigen::Vector3f characterForward(const Mesh& mesh);

/// A new project with an empty rig and one empty clip.
std::unique_ptr<Project> emptyProject();

/// Reads the mesh file `path` into a new project, turned +Y up. Throws MeshIoError naming
/// the file; Cancelled when `progress` returns false.
LoadedScene readMeshScene(const QString& path, const ProgressCallback& progress = {});
/// Reads a rigged glTF / GLB file as readMeshScene does, with its skin as the rig and its
/// animations as the clips (core's importGltfSkin, in the working frame), and builds the
/// deformer. `notes` gets what the import left out. Throws MeshIoError naming the file.
LoadedScene readSkinScene(const QString& path, std::vector<std::string>& notes, const ProgressCallback& progress = {});
/// Reads the mesh of `project` (read from `path`) and builds its deformer. Throws as
/// loadProjectMesh and Deformer do.
LoadedScene readProjectScene(Project project, const QString& path, bool acceptChangedMesh, bool modified,
                             const ProgressCallback& progress = {});

}  // namespace posemls::ui
