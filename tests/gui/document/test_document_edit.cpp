// The document's editing model: selection, pose and rig changes as undo steps with exact
// undo and redo, merging drags, auto keying, the clip and frame API, weights recomputed
// off the GUI thread (stale results dropped, cancel), and save / reopen.

#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTest>
#include <algorithm>
#include <fstream>
#include <map>

#include "common/eigen_qt.h"
#include "document/display_state.h"
#include "document/document.h"
#include "document/weights_service.h"
#include "gui_test_support.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/mesh.h"
#include "posemls/rig/rig_ops.h"

namespace posemls::ui {
namespace {

// A capsule-ish ball with a two-bone rig through it.
Rig twoBones() {
  Rig rig;
  rig.name = "ball";
  RigHandle a;
  a.name = "lower";
  a.type = HandleType::Ellipsoid;
  a.head = {0, -0.6f, 0};
  a.tail = {0, 0, 0};
  a.radius = 0.2f;
  RigHandle b = a;
  b.name = "upper";
  b.head = {0, 0, 0};
  b.tail = {0, 0.6f, 0};
  b.parent = 0;
  rig.handles = {a, b};
  return rig;
}

struct DocumentEdit : testing::Test {
  void SetUp() override {
    document.setMesh(test::uvSphere(16, 24, 0.8f), {}, "ball");
    document.setRig(twoBones(), "rig");
    ASSERT_TRUE(QTest::qWaitFor([&] { return document.deformer() != nullptr; }, 30000)) << "weights computed";
    document.undoStack()->clear();
  }
  Pose bent() const {
    Pose pose = document.pose();
    pose.locals[1].rotation = Eigen::Quaternionf(Eigen::AngleAxisf(0.8f, Eigen::Vector3f::UnitZ()));
    return pose;
  }
  Document document;
};

bool samePose(const Pose& a, const Pose& b) {
  if (a.locals.size() != b.locals.size()) return false;
  for (std::size_t i = 0; i < a.locals.size(); ++i) {
    if (a.locals[i].translation != b.locals[i].translation || a.locals[i].rotation.coeffs() != b.locals[i].rotation.coeffs() ||
        a.locals[i].scale != b.locals[i].scale)
      return false;
  }
  return true;
}

TEST_F(DocumentEdit, ABareMeshGetsAProjectWithAnEmptyRigAndOneClip) {
  document.setMesh(test::uvSphere(8, 12), "/tmp/ball.obj", "ball.obj");
  ASSERT_NE(document.project(), nullptr);
  EXPECT_TRUE(document.rig().handles.empty());
  EXPECT_EQ(document.project()->clips.size(), 1u);
  EXPECT_TRUE(document.filePath().isEmpty());
  EXPECT_EQ(document.deformer(), nullptr);
  EXPECT_EQ(document.display().positions(), document.restMesh().positions);
}

TEST_F(DocumentEdit, SelectionKeepsTheActiveHandleLast) {
  QSignalSpy changed(&document, &Document::selectionChanged);
  document.selectHandle(1);
  document.selectHandle(0, true);
  EXPECT_EQ(document.selection(), (std::vector<int>{1, 0}));
  EXPECT_EQ(document.activeHandle(), 0);
  document.selectHandle(0, true);  // shift-click on the active one deselects it
  EXPECT_EQ(document.selection(), std::vector<int>{1});
  document.setSelection({5, 1, -1});
  EXPECT_EQ(document.selection(), std::vector<int>{1}) << "out-of-range indices are dropped";
  EXPECT_EQ(changed.count(), 3);
}

TEST_F(DocumentEdit, APoseChangeDeformsAndUndoRedoRestoreExactly) {
  const auto restPositions = document.display().positions();
  const Pose rest = document.pose();
  QSignalSpy deformed(&document.display(), &DisplayState::deformed);
  document.setPose(bent(), "bend");
  EXPECT_GT(deformed.count(), 0);
  ASSERT_EQ(deformed.last().at(0).toDouble() >= 0.0, true);
  const auto bentPositions = document.display().positions();
  float moved = 0;
  for (std::size_t i = 0; i < bentPositions.size(); ++i) moved = std::max(moved, (bentPositions[i] - restPositions[i]).norm());
  EXPECT_GT(moved, 0.1f) << "the mesh follows the bone";
  EXPECT_EQ(document.undoStack()->count(), 1);
  document.undoStack()->undo();
  EXPECT_TRUE(samePose(document.pose(), rest));
  EXPECT_EQ(document.display().positions(), restPositions);
  document.undoStack()->redo();
  EXPECT_TRUE(samePose(document.pose(), bent()));
  EXPECT_EQ(document.display().positions(), bentPositions);
}

TEST_F(DocumentEdit, PreviewsMakeNoStepAndACommitMakesOne) {
  const PoseState before = document.poseState();
  for (int i = 1; i <= 5; ++i) {
    Pose pose = document.pose();
    pose.locals[1].rotation = Eigen::Quaternionf(Eigen::AngleAxisf(0.1f * float(i), Eigen::Vector3f::UnitZ()));
    document.previewPose(pose);
  }
  EXPECT_EQ(document.undoStack()->count(), 0);
  document.commitPose(before, "drag");
  EXPECT_EQ(document.undoStack()->count(), 1);
  // Steps with one merge key in a row merge (a spin box's arrows).
  for (int i = 0; i < 3; ++i) {
    Pose pose = document.pose();
    pose.locals[0].translation.x() += 0.05f;
    document.setPose(pose, "nudge", 42);
  }
  EXPECT_EQ(document.undoStack()->count(), 2);
  document.undoStack()->undo();
  EXPECT_FLOAT_EQ(document.pose().locals[0].translation.x(), 0.0f);
}

TEST_F(DocumentEdit, AutoKeyingKeysTheEditedHandlesAtTheCurrentFrame) {
  document.setCurrentFrame(10.0);
  document.setPose(bent(), "bend");
  const Clip& clip = document.clip();
  ASSERT_EQ(clip.tracks.count("upper"), 1u);
  EXPECT_EQ(clip.tracks.count("lower"), 0u) << "only what changed is keyed";
  EXPECT_EQ(clip.tracks.at("upper").rotation.size(), 1u);
  document.setCurrentFrame(0.0);
  EXPECT_TRUE(document.pose().locals[1].rotation.isApprox(bent().locals[1].rotation)) << "one key holds everywhere";
  document.undoStack()->undo();
  EXPECT_TRUE(document.clip().tracks.empty()) << "undo removes the key";
  document.setAutoKey(false);
  document.setPose(bent(), "bend");
  EXPECT_TRUE(document.clip().tracks.empty());
}

TEST_F(DocumentEdit, ReplacingTheClipIsAnUndoStepAndResamplesThePose) {
  QSignalSpy clipChanged(&document, &Document::clipChanged);
  QSignalSpy frameChanged(&document, &Document::currentFrameChanged);
  Clip clip = document.clip();
  insertKey(clip, "upper", RotationKey{0.0, Eigen::Quaternionf::Identity(), Interpolation::Linear});
  insertKey(clip, "upper",
            RotationKey{20.0, Eigen::Quaternionf(Eigen::AngleAxisf(1.0f, Eigen::Vector3f::UnitX())), Interpolation::Linear});
  document.replaceClip(clip, "keys");
  EXPECT_GT(clipChanged.count(), 0);
  document.setCurrentFrame(10.0);
  EXPECT_EQ(frameChanged.count(), 1);
  EXPECT_DOUBLE_EQ(document.currentFrame(), 10.0);
  EXPECT_NEAR(Eigen::AngleAxisf(document.pose().locals[1].rotation).angle(), 0.5f, 1e-4f);
  document.undoStack()->undo();
  EXPECT_TRUE(document.clip().tracks.empty());
  EXPECT_TRUE(document.pose().locals[1].isIdentity());
  Clip bad = clip;
  bad.fps = -1;
  EXPECT_THROW(document.replaceClip(bad, "bad"), ProjectError);
}

TEST_F(DocumentEdit, ARigChangeRecomputesTheWeightsInTheBackground) {
  QSignalSpy started(&document.weights(), &WeightsService::started);
  QSignalSpy finished(&document.weights(), &WeightsService::finished);
  Rig rig = document.rig();
  rig.handles[1].radius = 0.3f;
  document.setRig(rig, "radius");
  EXPECT_EQ(started.count(), 1);
  EXPECT_EQ(document.deformer(), nullptr) << "stale weights are not used";
  ASSERT_TRUE(QTest::qWaitFor([&] { return document.deformer() != nullptr; }, 30000));
  EXPECT_EQ(document.deformer()->handles()[1].radius, 0.3f);
  ASSERT_GE(finished.count(), 1);
  EXPECT_TRUE(finished.last().at(0).toBool());
  // Undo goes back to a rig whose weights are computed again.
  document.undoStack()->undo();
  EXPECT_EQ(document.rig().handles[1].radius, 0.2f);
  ASSERT_TRUE(QTest::qWaitFor([&] { return document.deformer() != nullptr; }, 30000));
  EXPECT_EQ(document.deformer()->handles()[1].radius, 0.2f);
}

TEST_F(DocumentEdit, OnlyTheLatestWeightsAreKeptAndCancelStops) {
  Rig rig = document.rig();
  for (float r : {0.25f, 0.3f, 0.35f}) {
    rig.handles[0].radius = r;
    document.setRig(rig, "radius");
  }
  ASSERT_TRUE(QTest::qWaitFor([&] { return document.deformer() != nullptr; }, 30000));
  EXPECT_EQ(document.deformer()->handles()[0].radius, 0.35f) << "earlier results were dropped";
  QSignalSpy finished(&document.weights(), &WeightsService::finished);
  rig.handles[0].radius = 0.4f;
  document.setRig(rig, "radius");
  document.weights().cancel();
  EXPECT_FALSE(document.weights().computing());
  ASSERT_GE(finished.count(), 1);
  EXPECT_FALSE(finished.last().at(0).toBool());
  QTest::qWait(50);
  EXPECT_EQ(document.deformer(), nullptr) << "cancelled: no deformer for this rig";
}

// The weights' worker deforms the pose shown when the build began, so that the arrival
// costs the GUI thread nothing at a million vertices; a pose or mode changed meanwhile
// must not leave that stale frame on screen.
TEST_F(DocumentEdit, ArrivingWeightsShowTheCurrentPoseAndModeWithTheirNormals) {
  const auto expectShows = [&](const Pose& pose, const char* what) {
    const Deformer reference(document.restMesh(), document.rig().deformationHandles(), document.options());
    std::vector<Eigen::Vector3f> expected(document.restMesh().positions.size()), normals;
    reference.deform(poseRig(document.rig(), pose), expected);
    computeVertexNormals(expected, document.restMesh().triangles, normals);
    ASSERT_EQ(document.display().positions().size(), expected.size()) << what;
    float worstPosition = 0, worstNormal = 0;
    for (std::size_t v = 0; v < expected.size(); ++v) {
      worstPosition = std::max(worstPosition, (document.display().positions()[v] - expected[v]).norm());
      worstNormal = std::max(worstNormal, (document.display().normals()[v] - normals[v]).norm());
    }
    EXPECT_LT(worstPosition, 1e-5f) << what;
    EXPECT_LT(worstNormal, 1e-4f) << what;
  };
  const Pose first = bent();
  document.setPose(first, "bend");
  Rig rig = document.rig();
  rig.handles[1].radius = 0.3f;
  document.setRig(rig, "radius");
  ASSERT_TRUE(QTest::qWaitFor([&] { return document.deformer() != nullptr; }, 30000));
  expectShows(first, "the pose of the request");

  // Changed before the result is delivered (delivery needs the event loop).
  rig.handles[1].radius = 0.25f;
  document.setRig(rig, "radius");
  Pose second = first;
  second.locals[0].rotation = Eigen::Quaternionf(Eigen::AngleAxisf(-0.5f, Eigen::Vector3f::UnitX()));
  document.previewPose(second);
  DeformOptions options = document.options();
  options.mode = TransformMode::Affine;
  document.setOptions(options, "mode");
  ASSERT_TRUE(QTest::qWaitFor([&] { return document.deformer() != nullptr; }, 30000));
  EXPECT_EQ(document.deformer()->options().mode, TransformMode::Affine);
  expectShows(second, "a pose and mode changed while the weights were computed");
}

TEST_F(DocumentEdit, ModeChangesKeepTheWeights) {
  DeformOptions options = document.options();
  options.mode = TransformMode::Similarity;
  QSignalSpy started(&document.weights(), &WeightsService::started);
  document.setOptions(options, "mode");
  EXPECT_EQ(started.count(), 0);
  ASSERT_NE(document.deformer(), nullptr);
  EXPECT_EQ(document.deformer()->options().mode, TransformMode::Similarity);
  options.weights.alpha = 1.0f;
  document.setOptions(options, "alpha");
  EXPECT_EQ(started.count(), 1);
  document.undoStack()->undo();
  document.undoStack()->undo();
  EXPECT_EQ(document.options().mode, TransformMode::Rigid);
}

TEST_F(DocumentEdit, RenamingAHandleRenamesItsTracks) {
  document.setPose(bent(), "bend");  // auto-keys "upper"
  document.renameHandle(1, "top");
  EXPECT_EQ(document.rig().handles[1].name, "top");
  EXPECT_EQ(document.clip().tracks.count("top"), 1u);
  EXPECT_EQ(document.clip().tracks.count("upper"), 0u);
  EXPECT_THROW(document.renameHandle(1, "lower"), RigError) << "names stay unique";
  document.undoStack()->undo();
  EXPECT_EQ(document.rig().handles[1].name, "upper");
  EXPECT_EQ(document.clip().tracks.count("upper"), 1u);
}

TEST_F(DocumentEdit, AddingAHandleKeepsThePoseOfTheOthers) {
  document.setPose(bent(), "bend");
  document.selectHandle(1);
  Rig rig = document.rig();
  RigHandle point;
  point.name = "tip";
  point.head = point.tail = {0, 0.8f, 0};
  point.radius = 0.05f;
  point.parent = 1;
  addHandle(rig, point);
  document.setRig(rig, "add");
  ASSERT_EQ(document.pose().locals.size(), 3u);
  EXPECT_TRUE(document.pose().locals[1].rotation.isApprox(bent().locals[1].rotation));
  EXPECT_TRUE(document.pose().locals[2].isIdentity());
  rig = document.rig();
  removeHandle(rig, 1);
  document.setRig(rig, "remove");
  EXPECT_TRUE(document.selection().empty()) << "the selection is cleared of what went";
}

TEST_F(DocumentEdit, SaveAndReopenGiveTheSameScene) {
  const auto dir = test::scratchDir("gui_document_save");
  const QString mesh = test::writeTextFile(dir / "ball.obj", "");
  {
    // A mesh file on disk for the project to reference.
    Mesh ball = test::uvSphere(12, 16, 0.8f);
    std::ofstream out(dir / "ball.obj");
    for (const auto& p : ball.positions) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (const auto& t : ball.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  document.open(mesh);
  document.setRig(twoBones(), "rig");
  ASSERT_TRUE(QTest::qWaitFor([&] { return document.deformer() != nullptr; }, 30000));
  Pose pose = document.pose();
  pose.locals[1].rotation = Eigen::Quaternionf(Eigen::AngleAxisf(0.6f, Eigen::Vector3f::UnitX()));
  document.setCurrentFrame(5.0);
  document.setPose(pose, "bend");
  EXPECT_FALSE(document.undoStack()->isClean());
  const QString project = toQString(dir / "sub" / "shot.posemls");
  std::filesystem::create_directories(dir / "sub");
  document.saveAs(project);
  EXPECT_TRUE(document.undoStack()->isClean());
  EXPECT_EQ(document.filePath(), project);

  Document reopened;
  reopened.open(project);
  EXPECT_EQ(reopened.rig().handles.size(), 2u);
  EXPECT_DOUBLE_EQ(reopened.currentFrame(), 5.0);
  EXPECT_TRUE(samePose(reopened.pose(), document.pose()));
  EXPECT_EQ(reopened.restMesh().positions, document.restMesh().positions);
  ASSERT_EQ(reopened.display().positions().size(), document.display().positions().size());
  for (std::size_t i = 0; i < document.display().positions().size(); ++i) {
    ASSERT_TRUE(reopened.display().positions()[i].isApprox(document.display().positions()[i], 1e-5f)) << i;
  }
}

TEST_F(DocumentEdit, AMeshMadeInCodeCannotBeSaved) {
  document.setMesh(test::uvSphere(8, 12), {}, "ball");
  try {
    document.saveAs(toQString(test::scratchDir("gui_document_nosave") / "x.posemls"));
    FAIL() << "no exception";
  } catch (const ProjectError& e) {
    EXPECT_NE(std::string(e.what()).find("no file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace posemls::ui

namespace posemls::ui {
namespace {

// A mesh in pieces (the ball split in two, its seam's vertices copied): the view gives
// both copies of a seam vertex one normal, posed too, so the seam shows no dark line
// (issue 34, item 7), while the positions stay the file's own.
TEST_F(DocumentEdit, PiecesShadeAsOneSurfaceAcrossTheirSeam) {
  const Mesh ball = test::uvSphere(16, 24, 0.8f);
  Mesh pieces = ball;
  std::map<std::uint32_t, std::uint32_t> copies;
  for (Triangle& t : pieces.triangles) {
    if ((ball.positions[t[0]] + ball.positions[t[1]] + ball.positions[t[2]]).x() <= 0.0f) continue;
    for (std::uint32_t& v : t) {
      const auto [it, added] = copies.try_emplace(v, std::uint32_t(pieces.positions.size()));
      if (added) pieces.positions.push_back(pieces.positions[v]);
      v = it->second;
    }
  }
  document.setMesh(pieces, {}, "pieces");
  document.setRig(twoBones(), "rig");
  ASSERT_TRUE(QTest::qWaitFor([&] { return document.deformer() != nullptr; }, 30000));
  document.setPose(bent(), "bend");
  const auto& positions = document.display().positions();
  const auto& normals = document.display().normals();
  ASSERT_EQ(normals.size(), pieces.vertexCount());
  std::size_t seam = 0;
  float worst = 0.0f;
  for (const auto& [original, copy] : copies) {
    bool originalUsed = false;
    for (const Triangle& t : pieces.triangles) originalUsed |= t[0] == original || t[1] == original || t[2] == original;
    if (!originalUsed || (positions[original] - positions[copy]).norm() > 1e-6f) continue;
    ++seam;
    worst = std::max(worst, (normals[original] - normals[copy]).norm());
  }
  EXPECT_GT(seam, 10u);
  EXPECT_LT(worst, 1e-5f);
}

}  // namespace
}  // namespace posemls::ui
