#pragma once
// The open document: the scene the widgets show and edit, and its undo history. Widgets
// read and edit the scene here, never the undo stack or core's pose path directly. Once
// anything is open there is a project (a bare mesh gets a new one with an empty rig and
// one empty clip, and no file until it is saved). Every change of the rig, the pose, the
// deformation options or the clip is a SnapshotCommand pushed on undoStack() by this
// object; drags show live previews (no undo step) and commit once at the end.
//
// The pose shown is the active clip's at the current frame (its FK pose plus any unkeyed
// edit, its IK chains solved: core's solvePose). With auto keying on (the default, as in
// Blender with the record button down) a committed pose change keys the edited handles at
// the current frame (core's autoKey), so the clip, the saved file and the view agree.
//
// Two parts of the document have their own objects: weights() (the deformer, rebuilt on a
// worker when an edit changes what the weights depend on) and display() (the posed
// positions, the globals as drawn, the display proxy while interacting). The document
// tells the display what to show after every change (showScene()).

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
#include "posemls/mls/deformer.h"
#include "posemls/project/project.h"
#include "posemls/rig/ik.h"

namespace posemls::ui {

class DisplayState;
class WeightsService;
struct BuiltDeformer;
struct FirstFrameRequest;
struct LoadedScene;
struct DisplayBuffers;

/// What a pose command restores: the pose and the active clip (auto keying edits it).
struct PoseState {
  Pose pose;
  Clip clip;
};

/// What a rig command restores: the rig, the pose (sized to it), every clip (renaming
/// a handle renames its tracks) and which one is active (adding or choosing a clip).
struct RigState {
  Rig rig;
  Pose pose;
  std::vector<Clip> clips;
  int activeClip = 0;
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
  /// Faces); weights are recomputed. One undo step. Emits meshChanged().
  void setMeshFrame(const MeshFrame& frame);
  /// The up axis the mesh file's structure gives (detectCharacterAxes on the file's own
  /// frame): what View > Up Axis > Auto chooses.
  UpAxis detectedUpAxis() const;
  /// The mesh file's X, Y and Z axes in the working frame (columns): what the X, Y and Z
  /// keys constrain a move to, so that after an up-axis override Z still means the file's Z.
  Eigen::Matrix3f fileAxes() const;
  /// The direction the character faces in the working frame, level (+Z when its shape
  /// tells none): the Front and Side views look at it from there. Read with the scene, or
  /// on first use.
  Eigen::Vector3f characterForward() const;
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
  /// A ray-cast grid over the rest mesh (built on first use, kept until the mesh changes).
  const TriangleGrid& restGrid() const;
  /// The rest mesh's validation report with its orientation (made on first use, kept until
  /// the mesh changes: the status bar, the flip question and the Mesh Report share it).
  const MeshReport& restMeshReport() const;

  /// What the view shows: the posed positions (always the full mesh), the globals as
  /// drawn, interactions and the display proxy.
  DisplayState& display() { return *display_; }
  const DisplayState& display() const { return *display_; }
  /// The weights: progress, cancel, influence.
  WeightsService& weights() { return *weights_; }
  const WeightsService& weights() const { return *weights_; }
  /// The deformer whose weights hold for the current rig and options, or nullptr (an
  /// empty rig, or weights still being computed).
  const Deformer* deformer() const;

  /// The open project (rig, clips, settings); never null once something is open.
  const Project* project() const { return project_.get(); }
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
  /// Global transforms of the handles as drawn: the pose's, or identities while editing
  /// the rig (display().globals()).
  const std::vector<Eigen::Affine3f>& globals() const;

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
  RigState rigState() const { return {project_->rig, pose_, project_->clips, project_->activeClip}; }
  /// Puts back the rig a preview replaced (a cancelled joint drag), no undo step.
  void cancelRigPreview(const RigState& before) { restoreRigState(before); }
  /// Renames handle `index` (its tracks in every clip follow). Throws RigError.
  void renameHandle(int index, const QString& name);

  /// Sets the deformation options as one undo step (mergeable); a change of the weight
  /// options recomputes the weights, a change of mode only re-deforms.
  void setOptions(const DeformOptions& options, const QString& text, int mergeKey = -1);

  /// Adds `clip` (an imported motion) after the others and makes it the active one, one
  /// undo step; with `rig` (the rig with the IK chains the clip's planted feet added) it
  /// replaces the rig in the same step. Throws ProjectError (validateClip) for an invalid
  /// clip or a name taken, RigError for a rig that does not validate.
  void addClip(Clip clip, const QString& text, const Rig* rig = nullptr);
  /// Makes clip `index` the active one (the timeline, the pose, export's first), one undo
  /// step; nothing for the active one or an index out of range.
  void setActiveClip(int index);

  /// Replaces the active clip as one undo step (none when it is the same) and re-samples
  /// the pose at the current frame; a clip preview ends. Steps with the same `mergeKey`
  /// >= 0 in a row merge (spin-box steps). Every clip edit comes here: the timeline's, the
  /// graph editor's, keys, IK drags. Throws ProjectError (validateClip) for an invalid
  /// clip, leaving the document unchanged.
  void replaceClip(const Clip& clip, const QString& text, int mergeKey = -1);
  /// Shows the pose of `preview` at the current frame (FK and IK from it) without an undo
  /// step and without changing the clip: a key drag in the timeline or graph editor.
  void previewClip(const Clip& preview);
  /// Ends a clip preview: the active clip's pose is shown again.
  void endClipPreview();
  /// The clip being previewed, or nullptr.
  const Clip* clipPreview() const { return clipPreview_ ? &*clipPreview_ : nullptr; }
  /// Insert Key (I): keys the named handles (all when empty) at the current frame with the
  /// pose shown, one undo step. Throws RigError for a name the rig lacks.
  void insertKeys(const std::vector<std::string>& handles);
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

  // ---- IK chains (document_ik.cpp) -------------------------------------------------------
  /// Each chain's controls at the current frame (sampled from the clip shown).
  std::vector<IkControls> ikControls() const;
  /// The pose shown: the FK pose with every chain solved on it by the clip shown (core's
  /// solvePose, as evaluatePose does for bake, sample and export), what the view deforms
  /// and draws, proxy or full.
  Pose solvedPose() const;
  /// Adds a two-bone chain ending at handle `end` (makeIkChain) as one rig undo step.
  /// Throws RigError (no grandparent, already in a chain, ...).
  void addIkChain(int end);
  /// Keys chain `chain`'s target (or its pole point) at the current frame so that it sits
  /// at `world`; one undo step per `mergeKey` run (a drag). Targets are always keyed.
  void moveIkControl(int chain, bool pole, const Eigen::Vector3f& world, int mergeKey = -1);
  /// Bakes the IK of every chain into FK keys over the active clip (bakeIkToFk), one step.
  void bakeIkToFk();

 signals:
  /// A new rest mesh replaced the old one (new topology): everything derived is stale.
  void meshChanged();
  /// A mesh file was opened or imported (not a project): the window may offer to flip it.
  void meshFileOpened();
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
  /// Something failed outside a caller's reach (deforming after an undo, say): core's message.
  void errorOccurred(const QString& message);

 private:
  void openMesh(const QString& path);
  void openProject(const QString& path);
  void writeProject(const QString& path);
  /// The rest mesh was replaced or turned under the same project: drops what was derived
  /// from it (grid, report, weights, undo history) and marks the document modified.
  /// `display` holds rest_'s buffers when made already (by the reader), else made here.
  void restMeshReplaced(DisplayBuffers display);
  /// Drops what was derived from the rest mesh (grid, report, weights) and shows it anew.
  void restMeshChanged(DisplayBuffers display);
  /// Puts `frame` in place (setMeshFrame and its undo step).
  void applyMeshFrame(const MeshFrame& frame);
  /// The clip the pose is shown from: the preview while there is one, else the active clip.
  const Clip& shownClip() const;
  /// The active clip's FK pose at the current frame (sampleClip: its one call in ui/).
  void resamplePose();
  void matchPoseToRig(const Rig& oldRig);
  /// Tells the display what to show: the rig at rest, or posed by solvedPose().
  void showScene();
  /// Asks the weights service for the current rig's and options' weights.
  void requestWeights();
  FirstFrameRequest firstFrameRequest() const;  ///< the pose shown now, for the weights' worker
  void weightsReady(BuiltDeformer& built);
  void remapSelection(const Rig& oldRig);  ///< keeps the selected handles that are still there, by name

  // What the undo commands put back.
  void restorePoseState(const PoseState& state);
  void restoreRigState(const RigState& state);
  /// Shows clip `index` (no undo step: addClip and setActiveClip push one).
  void switchToClip(int index);
  void restoreOptions(const DeformOptions& options);
  void restoreClip(const Clip& clip);

  Mesh rest_;
  QString filePath_;
  QString meshPath_;
  QString displayName_;
  QUndoStack undoStack_;
  std::unique_ptr<Project> project_;
  Pose pose_;
  std::optional<Clip> clipPreview_;
  std::vector<int> selection_;
  bool autoKey_ = true;
  bool editingRig_ = false;
  WeightsService* weights_;
  DisplayState* display_;
  mutable std::unique_ptr<TriangleGrid> grid_;
  mutable std::optional<MeshReport> report_;
  mutable std::optional<Eigen::Vector3f> forward_;
};

}  // namespace posemls::ui
