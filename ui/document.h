#pragma once
// The open document: the scene the widgets show and edit, and its undo history.
// Widgets talk to this object, never to core directly; every later change to the scene
// (rig, pose, animation) is a QUndoCommand pushed on undoStack().

#include <Eigen/Core>
#include <QObject>
#include <QString>
#include <QUndoStack>
#include <vector>

#include <memory>

#include "posemls/deformer.h"
#include "posemls/mesh.h"
#include "posemls/project.h"

namespace posemls::ui {

class Document : public QObject {
  Q_OBJECT

 public:
  /// What a file is, judged by its extension. Opening routes on this in one place.
  enum class FileKind { Mesh, Project, Unknown };

  explicit Document(QObject* parent = nullptr);

  /// The kind of file `path` is by its extension (case-insensitive).
  static FileKind fileKind(const QString& path);
  /// True when open() knows the file's kind (it may still fail to read it).
  static bool canOpen(const QString& path) { return fileKind(path) != FileKind::Unknown; }
  /// A QFileDialog name filter of every file open() reads, then "All files (*)".
  static QString openFileFilter();

  /// Opens `path` by its kind (a mesh, or a .posemls project). The document is left
  /// unchanged on failure. Throws posemls::Error (MeshIoError for a bad mesh) whose
  /// message names the file.
  void open(const QString& path);
  /// Replaces the scene with the bundled example figure (posemls::makeFigure(), made on
  /// the first call and kept for the next).
  void openFigure();
  /// Replaces the scene with `mesh` read from `path` (empty for a mesh made in code),
  /// shown as `displayName`; clears the undo history. Emits meshChanged().
  void setMesh(Mesh mesh, const QString& path, const QString& displayName);

  /// The rest (undeformed) mesh.
  const Mesh& restMesh() const { return rest_; }
  /// The displayed (posed) positions and their unit normals, #V by 3 each.
  const std::vector<Eigen::Vector3f>& positions() const { return positions_; }
  const std::vector<Eigen::Vector3f>& normals() const { return normals_; }
  /// Replaces the displayed positions (same count as the rest mesh), recomputes the
  /// normals and emits positionsChanged(). For the deformer to stream each frame.
  /// Throws posemls::Error if the count differs from the rest mesh's.
  void setDisplayedPositions(const std::vector<Eigen::Vector3f>& positions);

  /// The open project (rig, clips, settings), or nullptr when a bare mesh is open.
  const Project* project() const { return project_.get(); }
  /// The project's deformer (weights precomputed), or nullptr without a project.
  const Deformer* deformer() const { return deformer_.get(); }

  /// The file the scene came from; empty for the bundled figure or a mesh made in code.
  QString filePath() const { return filePath_; }
  /// A short name for titles: the file name, or "figure" for the bundled one.
  QString displayName() const { return displayName_; }

  QUndoStack* undoStack() { return &undoStack_; }

 signals:
  /// A new rest mesh replaced the old one (new topology): everything derived is stale.
  void meshChanged();
  /// The displayed positions moved; the topology is the same.
  void positionsChanged();
  /// The document now stands for another file (empty: none).
  void filePathChanged(const QString& path);

 private:
  void openMesh(const QString& path);
  void openProject(const QString& path);

  Mesh rest_;
  std::vector<Eigen::Vector3f> positions_;
  std::vector<Eigen::Vector3f> normals_;
  QString filePath_;
  QString displayName_;
  QUndoStack undoStack_;
  std::unique_ptr<Project> project_;
  std::unique_ptr<Deformer> deformer_;
};

}  // namespace posemls::ui
