#pragma once
// Opening a project whose mesh went missing or changed: say what happened and let the
// user locate the mesh (or open the changed one anyway), instead of failing.

#include <QString>
#include <functional>

#include "posemls/project/project_mesh.h"

class QWidget;

namespace posemls::ui {

/// What the user chose about a missing or changed mesh.
struct MeshProblemAnswer {
  enum class Choice { Cancel, OpenAnyway, Locate } choice = Choice::Cancel;
  QString locatedPath;  ///< for Locate: the mesh file the user picked
};

/// Asks about `check` (Missing or Changed; OpenAnyway only makes sense for Changed).
using MeshProblemQuestion = std::function<MeshProblemAnswer(const ProjectMeshCheck& check)>;

/// The default question: a message box saying what happened, with Locate Mesh..., Open
/// Anyway (a changed mesh) and Cancel; Locate opens a file dialog for meshes.
MeshProblemQuestion meshProblemDialog(QWidget* parent);

/// The project as it should open: unchanged when its mesh is fine; else `question` decides
/// (a located mesh is relinked into the project). Returns false if the user cancelled.
/// `acceptChanged` and `modified` say how to open it (Document::openLoadedProject).
/// Throws posemls::Error naming the file if a located mesh cannot be read.
bool resolveProjectMesh(Project& project, const QString& projectPath, const MeshProblemQuestion& question, bool& acceptChanged,
                        bool& modified);

}  // namespace posemls::ui
