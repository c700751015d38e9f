#include "dialogs/mesh_relink.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QMessageBox>
#include <QPushButton>

#include "common/eigen_qt.h"
#include "document/document.h"
#include "posemls/mesh/mesh_io.h"

namespace posemls::ui {

MeshProblemQuestion meshProblemDialog(QWidget* parent) {
  return [parent](const ProjectMeshCheck& check) {
    QMessageBox box(QMessageBox::Warning, QObject::tr("The project's mesh"), QString::fromStdString(check.message),
                    QMessageBox::Cancel, parent);
    QPushButton* locate = box.addButton(QObject::tr("Locate Mesh..."), QMessageBox::AcceptRole);
    QPushButton* anyway = check.state == ProjectMeshState::Changed
                              ? box.addButton(QObject::tr("Open Anyway"), QMessageBox::DestructiveRole)
                              : nullptr;
    box.exec();
    MeshProblemAnswer answer;
    if (box.clickedButton() == anyway && anyway) {
      answer.choice = MeshProblemAnswer::Choice::OpenAnyway;
    } else if (box.clickedButton() == locate) {
      answer.locatedPath = QFileDialog::getOpenFileName(parent, QObject::tr("Locate the mesh"),
                                                        toQString(check.resolved.parent_path()), Document::meshFileFilter());
      if (!answer.locatedPath.isEmpty()) answer.choice = MeshProblemAnswer::Choice::Locate;
    }
    return answer;
  };
}

bool resolveProjectMesh(Project& project, const QString& projectPath, const MeshProblemQuestion& question, bool& acceptChanged,
                        bool& modified) {
  acceptChanged = modified = false;
  const ProjectMeshCheck check = checkProjectMesh(project, toPath(projectPath));
  if (check.state == ProjectMeshState::Found || check.state == ProjectMeshState::Builtin) return true;
  const MeshProblemAnswer answer = question(check);
  switch (answer.choice) {
    case MeshProblemAnswer::Choice::Cancel: return false;
    case MeshProblemAnswer::Choice::OpenAnyway: {
      // Record the file as it is now, so the next save does not ask again.
      const Mesh mesh = loadMesh(check.resolved);
      relinkProjectMesh(project, toPath(projectPath), check.resolved, mesh.vertexCount());
      modified = true;
      return true;
    }
    case MeshProblemAnswer::Choice::Locate: {
      const Mesh mesh = loadMesh(toPath(answer.locatedPath));  // a bad file fails here, naming it
      relinkProjectMesh(project, toPath(projectPath), toPath(answer.locatedPath), mesh.vertexCount());
      acceptChanged = true;
      modified = true;
      return true;
    }
  }
  return false;
}

}  // namespace posemls::ui
