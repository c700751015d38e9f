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

/// Everything a document needs to show a newly opened file.
struct LoadedScene {
  Mesh mesh;                            ///< in the working frame
  std::unique_ptr<Project> project;     ///< never null
  std::shared_ptr<Deformer> deformer;   ///< null for an empty rig
  std::optional<MeshReport> report;     ///< the rest mesh's report, when made already
  VertexNormals normalIndex;            ///< the rest mesh's, when built already
  QString filePath;                     ///< the project file, empty for a mesh
  QString meshPath;                     ///< the mesh file, empty for the figure
  QString displayName;
  bool meshFile = false;  ///< a mesh file, not a project: the window may offer to flip it
  bool modified = false;  ///< differs from its file (a relinked mesh, say)
};

/// A new project with an empty rig and one empty clip.
std::unique_ptr<Project> emptyProject();

/// Reads the mesh file `path` into a new project, turned +Y up. Throws MeshIoError naming
/// the file; Cancelled when `progress` returns false.
LoadedScene readMeshScene(const QString& path, const ProgressCallback& progress = {});
/// Reads the mesh of `project` (read from `path`) and builds its deformer. Throws as
/// loadProjectMesh and Deformer do.
LoadedScene readProjectScene(Project project, const QString& path, bool acceptChangedMesh, bool modified,
                             const ProgressCallback& progress = {});

}  // namespace posemls::ui
