#pragma once
// The open document: the scene the widgets show and edit, and its undo history.
// Widgets talk to this object, never to core directly. Once anything is open there is a
// project (a bare mesh gets a new one with an empty rig and one empty clip, and no file
// until it is saved). Every change of the rig, the pose, the deformation options or the
// clip is a QUndoCommand (ui/commands/) pushed on undoStack(); drags show live previews
// (no undo step) and commit once at the end.
//
// The pose is sampled from the active clip at the current frame. With auto keying on (the
// default, as in Blender with the record button down) a committed pose change keys the
// edited handles at the current frame, so the clip, the saved file and the view agree.
//
// Deformation runs synchronously whenever the pose changes (about a millisecond on the
// figure). A change of the rig or of the weight options rebuilds the Deformer (its
// weights) on a worker thread; until it is ready the mesh keeps its last shape.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <QObject>
#include <QString>
#include <QUndoStack>
#include <memory>
#include <optional>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/mesh/mesh_report.h"
#include "posemls/mesh/vertex_normals.h"
#include "posemls/mls/deformer.h"
#include "posemls/project/project.h"
#include "posemls/rig/ik.h"

namespace posemls::ui {

class WeightsJob;
struct BuiltDeformer;
struct FirstFrameRequest;
class DisplayProxy;
struct LoadedScene;
struct DisplayBuffers;

/// What a pose command restores: the pose and the active clip (auto keying edits it).
struct PoseState {
  Pose pose;
  Clip clip;
};

/// What a rig command restores: the rig, the pose (sized to it) and every clip (renaming
/// a handle renames its tracks).
struct RigState {
  Rig rig;
  Pose pose;
  std::vector<Clip> clips;
};

class Document : public QObject {
  Q_OBJECT

 public:
  /// What a file is, judged by its extension. Opening routes on this in one place.
  enum class FileKind { Mesh, Project, Unknown };

  explicit Document(QObject* parent = nullptr);
  ~Document() override;

  /// The kind of file `path` is by its extension (case-insensitive).
  static FileKind fileKind(const QString& path);
  /// True when open() knows the file's kind (it may still fail to read it).
  static bool canOpen(const QString& path) { return fileKind(path) != FileKind::Unknown; }
  /// A QFileDialog name filter of every file open() reads, then "All files (*)".
  static QString openFileFilter();
  /// A QFileDialog name filter of the meshes core reads.
  static QString meshFileFilter();

  // ---- Files (document.cpp) ------------------------------------------------------------

  /// Opens `path` by its kind: a .posemls project, or a mesh as a new unsaved project. The
  /// document is left unchanged on failure. Throws posemls::Error (MeshIoError for a bad
  /// mesh, ProjectError for a bad project) whose message names the file.
  void open(const QString& path);
  /// Opens `project`, already read from `path` (e.g. after the user located its mesh), as
  /// open() would; `acceptChangedMesh` opens a mesh whose content changed since the
  /// project was saved; `modified` leaves the document with unsaved changes (the project
  /// differs from the file). Throws as open().
  void openLoadedProject(Project project, const QString& path, bool acceptChangedMesh = false, bool modified = false);
  /// Replaces the scene with the bundled example figure (posemls::makeFigure(), made on
  /// the first call and kept for the next) in a new project with an empty rig.
  void openFigure();
  /// Shows a scene read by readMeshScene or readProjectScene (scene_loading.h), perhaps
  /// on a worker thread: what open() does after reading.
  void installScene(LoadedScene scene);
  /// Replaces the scene with `mesh` read from `meshPath` (empty for a mesh made in code),
  /// shown as `displayName`, in a new project with an empty rig and one empty clip;
  /// clears the undo history. Emits meshChanged().
  void setMesh(Mesh mesh, const QString& meshPath, const QString& displayName);
  /// Replaces the rest mesh with the one in `path` keeping the rig and the animation
  /// (weights are recomputed). Not undoable: clears the history and marks the document
  /// modified. Throws MeshIoError naming the file.
  void importMesh(const QString& path);
  /// importMesh() after reading: the mesh of a scene read by readMeshScene.
  void importScene(LoadedScene scene);
  /// The mesh file's frame the document shows it in (its up axis turned to +Y, its faces
  /// flipped or not): the project stores it (mesh_frame.h).
  MeshFrame meshFrame() const;
  /// Turns the mesh, the rig and every key into another frame (View > Up Axis, Flip
  /// Faces); weights are recomputed. Not undoable, like Import Mesh: clears the history
  /// and marks the document modified. Emits meshChanged().
  void setMeshFrame(const MeshFrame& frame);
  /// Writes the project to filePath(). Throws ProjectError if it has no file yet or the
  /// write fails (the previous file survives), or if the mesh was made in code.
  void save();
  /// Writes the project to `path` (the mesh is referenced relative to its folder) and
  /// makes it the document's file. Throws ProjectError as save().
  void saveAs(const QString& path);
  /// Stores what the viewport shows, saved with the project (no undo step).
  void setViewSettings(const ViewSettings& view);

  /// The rest (undeformed) mesh.
  const Mesh& restMesh() const { return rest_; }
  /// The posed positions of every rest vertex and their unit normals, #V by 3 each:
  /// always the full mesh (while the view draws the display proxy they are deformed on
  /// first use), so nothing saved or exported ever sees the proxy.
  const std::vector<Eigen::Vector3f>& positions() const;
  const std::vector<Eigen::Vector3f>& normals() const;
  /// Replaces the displayed positions (same count as the rest mesh), recomputes the
  /// normals and emits positionsChanged(). Throws posemls::Error if the count differs.
  void setDisplayedPositions(const std::vector<Eigen::Vector3f>& positions);
  /// A ray-cast grid over the rest mesh (built on first use, kept until the mesh changes).
  const TriangleGrid& restGrid() const;
  /// The rest mesh's validation report with its orientation (made on first use, kept until
  /// the mesh changes: the status bar, the flip question and the Mesh Report share it).
  const MeshReport& restMeshReport() const;

  /// The open project (rig, clips, settings); never null once something is open.
  const Project* project() const { return project_.get(); }
  /// The deformer matching the current rig and options, or nullptr (an empty rig, or
  /// weights still being computed).
  const Deformer* deformer() const { return deformerCurrent_ ? deformer_.get() : nullptr; }

  /// The project file; empty until a new project is saved.
  QString filePath() const { return filePath_; }
  /// The mesh file of the project (absolute); empty for the figure or a mesh made in code.
  QString meshPath() const { return meshPath_; }
  /// What was last opened (the project, else the mesh): for recent files.
  QString sourcePath() const { return filePath_.isEmpty() ? meshPath_ : filePath_; }
  /// A short name for titles: the project's file name, the mesh's, or "figure".
  QString displayName() const { return displayName_; }

  QUndoStack* undoStack() { return &undoStack_; }

  // ---- Scene state (document_edit.cpp) --------------------------------------------------

  const Rig& rig() const { return project_->rig; }
  const Pose& pose() const { return pose_; }
  const DeformOptions& options() const { return project_->deformation; }
  const Clip& clip() const { return project_->clip(); }
  double currentFrame() const { return project_->currentFrame; }
  /// Global transforms of the handles as drawn: the pose's, or identities while editing the rig.
  const std::vector<Eigen::Affine3f>& globals() const { return globals_; }

  /// Selected handle indices, the active (last clicked) one last.
  const std::vector<int>& selection() const { return selection_; }
  /// The active handle, or -1.
  int activeHandle() const { return selection_.empty() ? -1 : selection_.back(); }
  /// Selects `handles` (out-of-range and repeated indices dropped; the last is active).
  void setSelection(std::vector<int> handles);
  /// Selects `handle` alone, or with `add` adds it (making it active; an active one is removed).
  void selectHandle(int handle, bool add = false);

  /// Shows `pose` (deforming the mesh) without an undo step: for drags.
  void previewPose(const Pose& pose);
  /// Pushes one undo step from `before` to the pose shown now (auto keying the handles that
  /// changed). Steps with the same `mergeKey` >= 0 in a row merge into one.
  void commitPose(const PoseState& before, const QString& text, int mergeKey = -1);
  /// previewPose + commitPose in one.
  void setPose(const Pose& pose, const QString& text, int mergeKey = -1);
  /// The state commitPose starts from: the shown pose and the active clip.
  PoseState poseState() const { return {pose_, project_->clip()}; }

  /// Shows `rig` (the pose is matched to it by handle name) without an undo step and
  /// without recomputing weights: for joint drags.
  void previewRig(const Rig& rig);
  /// Pushes one undo step from `before` to the rig shown now and recomputes the weights.
  void commitRig(const RigState& before, const QString& text, int mergeKey = -1);
  /// previewRig + commitRig in one.
  void setRig(const Rig& rig, const QString& text, int mergeKey = -1);
  RigState rigState() const { return {project_->rig, pose_, project_->clips}; }
  /// Renames handle `index` (its tracks in every clip follow). Throws RigError.
  void renameHandle(int index, const QString& name);

  /// Sets the deformation options as one undo step (mergeable); a change of the weight
  /// options recomputes the weights, a change of mode only re-deforms.
  void setOptions(const DeformOptions& options, const QString& text, int mergeKey = -1);

  /// Replaces the active clip as one undo step and re-samples the pose at the current frame.
  /// Steps with the same `mergeKey` >= 0 in a row merge (a key drag). Throws ProjectError
  /// (validateClip) for an invalid clip, leaving the document unchanged.
  void replaceClip(const Clip& clip, const QString& text, int mergeKey = -1);
  /// Moves to `frame`: the pose is re-sampled from the active clip (dropping unkeyed
  /// changes) and the mesh deformed. Not an undo step. currentFrameChanged() is emitted
  /// only when the frame differs, poseChanged() always.
  void setCurrentFrame(double frame);

  /// Whether committed pose changes key the active clip at the current frame.
  bool autoKey() const { return autoKey_; }
  void setAutoKey(bool on) { autoKey_ = on; }

  /// Rig editing (Blender's edit mode): handles and mesh are shown at rest.
  bool editingRig() const { return editingRig_; }
  void setEditingRig(bool on);

  /// Whether weights are being computed on the worker thread.
  bool computingWeights() const;
  /// Stops the weight computation; the mesh keeps its shape until the next rig change.
  void cancelWeights();
  /// Handle `handle`'s normalised weight per vertex (#V, in [0, 1]), or empty without
  /// current weights.
  std::vector<float> influence(int handle) const;

  // ---- IK chains (document_ik.cpp) -------------------------------------------------------
  /// Each chain's controls at the current frame (sampled from the active clip).
  std::vector<IkControls> ikControls() const;
  /// The pose shown: the FK pose with every chain solved on it (as evaluatePose does for
  /// bake, sample and export), what the view deforms and draws, proxy or full.
  Pose solvedPose() const;
  /// Adds a two-bone chain ending at handle `end` (makeIkChain) as one rig undo step.
  /// Throws RigError (no grandparent, already in a chain, ...).
  void addIkChain(int end);
  /// Keys chain `chain`'s target (or its pole point) at the current frame so that it sits
  /// at `world`; one undo step per `mergeKey` run (a drag). Targets are always keyed.
  void moveIkControl(int chain, bool pole, const Eigen::Vector3f& world, int mergeKey = -1);
  /// Bakes the IK of every chain into FK keys over the active clip (bakeIkToFk), one step.
  void bakeIkToFk();

  // ---- Interaction and the display proxy (document_display.cpp) ------------------------

  /// A drag, a modal transform or playback starts (calls nest); until the matching
  /// endInteraction() the view may draw the display proxy instead of the full mesh.
  void beginInteraction();
  /// The interaction ended: the full mesh is deformed and shown again.
  void endInteraction();
  bool interacting() const { return interactions_ > 0; }
  /// True while the view should draw displayProxy() rather than the full mesh: interacting,
  /// the proxy built and the weights current.
  bool showingProxy() const { return showingProxy_; }
  const DisplayProxy& displayProxy() const { return *proxy_; }
  /// The vertices of the display proxy (`proxy`, when it is built) or of the full mesh
  /// posed by `pose` (IK already solved), for the onion skin's ghosts; the rest positions
  /// without a deformer.
  std::vector<Eigen::Vector3f> posedForDisplay(const Pose& pose, bool proxy) const;
  /// The proxy size (DisplayProxy::setTargetSetting: -1 automatic, 0 off); rebuilds it.
  void setProxySetting(int vertices);
  int proxySetting() const;

  /// What the last display update cost (for the status bar and the pipeline benchmark).
  struct UpdateTimings {
    double deformMs = 0.0;   ///< the MLS deformation (0 at rest)
    double normalsMs = 0.0;  ///< the vertex normals
    std::size_t vertices = 0;  ///< how many vertices were updated (the proxy's, or all)
  };
  const UpdateTimings& lastUpdateTimings() const { return timings_; }

  // ---- For the undo commands (ui/commands/) ---------------------------------------------
  void restorePoseState(const PoseState& state);
  void restoreRigState(const RigState& state);
  void restoreOptions(const DeformOptions& options);
  void restoreClip(const Clip& clip);

 signals:
  /// A new rest mesh replaced the old one (new topology): everything derived is stale.
  void meshChanged();
  /// A mesh file was opened or imported (not a project): the window may offer to flip it.
  void meshFileOpened();
  /// The displayed positions moved; the topology is the same.
  void positionsChanged();
  /// The document now stands for another project file (empty: none).
  void filePathChanged(const QString& path);
  void selectionChanged();
  void poseChanged();
  /// The rig's handles changed (geometry, names, hierarchy, count).
  void rigChanged();
  void optionsChanged();
  /// The active clip's keys or range changed.
  void clipChanged();
  void currentFrameChanged(double frame);
  void editingRigChanged(bool on);
  /// The mesh was deformed, taking `milliseconds`.
  void deformed(double milliseconds);
  /// Weights: started, progress in [0, 1], and finished (`ok` false: failed or cancelled).
  void weightsStarted();
  void weightsProgress(double fraction);
  void weightsFinished(bool ok, const QString& message);
  /// Something failed outside a caller's reach (deforming after an undo, say): core's message.
  void errorOccurred(const QString& message);

 private:
  void openMesh(const QString& path);
  void openProject(const QString& path);
  void writeProject(const QString& path);
  void updateDisplay();  ///< globals and displayed positions from the pose
  /// The rest mesh was replaced or turned under the same project: drops what was derived
  /// from it (grid, report, deformer, undo history) and marks the document modified.
  /// `display` holds rest_'s buffers when made already (by the reader), else made here.
  void restMeshReplaced(DisplayBuffers display);
  bool updateProxy();    ///< deforms the proxy instead when it should be shown; false if not
  void meshReplaced(DisplayBuffers display);  ///< the rest mesh changed: normals index and proxy anew
  void ensureFullPositions() const;  ///< deforms the full mesh if the proxy was shown instead
  void matchPoseToRig(const Rig& oldRig);
  void requestWeights();  ///< rebuild the deformer if the rig or weight options changed
  void acceptDeformer(BuiltDeformer built);
  /// Shows the first frame the weights' worker deformed; false if the pose or mode changed
  /// since (or the proxy is shown), and the caller deforms anew.
  bool showPrecomputedFrame(BuiltDeformer& built);
  FirstFrameRequest firstFrameRequest() const;  ///< the pose shown now, for the weights' worker
  void weightsFailed(const QString& message, bool cancelled);
  std::string weightsKey() const;
  void refreshDeformerCurrent();
  void remapSelection(const Rig& oldRig);  ///< keeps the selected handles that are still there, by name

  Mesh rest_;
  mutable std::vector<Eigen::Vector3f> positions_;  // mutable: deformed on first use after the proxy was shown
  mutable std::vector<Eigen::Vector3f> normals_;
  mutable bool fullStale_ = false;  ///< positions_ lag the pose (the proxy was shown)
  /// rest_'s vertex-to-triangle index, for parallel normals (shared with the weights' worker)
  std::shared_ptr<const VertexNormals> normalIndex_ = std::make_shared<const VertexNormals>();
  DisplayProxy* proxy_;
  int interactions_ = 0;
  bool showingProxy_ = false;
  UpdateTimings timings_;
  std::vector<Eigen::Affine3f> globals_;
  QString filePath_;
  QString meshPath_;
  QString displayName_;
  QUndoStack undoStack_;
  std::unique_ptr<Project> project_;
  Pose pose_;
  std::vector<int> selection_;
  bool autoKey_ = true;
  bool editingRig_ = false;

  std::shared_ptr<Deformer> deformer_;
  bool deformerCurrent_ = false;  ///< deformer_ was built for the current rig and weight options
  std::string deformerKey_;       ///< weightsKey() deformer_ was built for
  std::string requestedKey_;      ///< weightsKey() of the running build (empty: none)
  WeightsJob* weightsJob_;
  mutable std::unique_ptr<TriangleGrid> grid_;
  mutable std::optional<MeshReport> report_;
};

}  // namespace posemls::ui
