// The hard-mesh corpus (tests/support/hard_meshes.h) end to end in core: detect the up
// axis and the orientation, fit the biped, check every chain independently, pose and
// export. Every variant gives a rig whose placed chains are inside and in their own limbs,
// or a report naming what failed; the closed, whole variants must fit completely. On
// those, two-bone IK is tried as an animator would: a chain added to the posed left leg
// moves nothing, then the foot lifted along the mesh's own up is reached with the bones'
// lengths kept, the knee bending forward, and the deformed mesh finite.
// The 500k-vertex subdivided case runs with POSEMLS_LARGE_TESTS=1.

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

#include "hard_meshes.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/export/gltf_export.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/mesh/mesh_up_axis.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/ik.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "posemls/shape/character_axes.h"
#include "posemls/shape/shape_analysis.h"
#include "test_clips.h"
#include "test_paths.h"

using namespace posemls;

namespace {

Eigen::Vector3f pivotOf(const Rig& rig, const Pose& pose, int handle) {
  return globalTransforms(rig, pose)[std::size_t(handle)] * rig.handles[std::size_t(handle)].pivot();
}

void checkLegIk(const test::HardMesh& hard, Rig rig) {
  const int thigh = rig.find("thigh.L"), shin = rig.find("shin.L"), foot = rig.find("foot.L");
  ASSERT_GE(thigh, 0);
  ASSERT_GE(shin, 0);
  ASSERT_GE(foot, 0);
  // The leg posed first (hip forward, knee bent about the mesh's own side axis), as a
  // user would before reaching for IK.
  const Eigen::Vector3f side =
      (rig.handles[std::size_t(rig.find("thigh.R"))].head - rig.handles[std::size_t(thigh)].head).normalized();
  Pose pose = Pose::rest(rig.handles.size());
  pose.locals[std::size_t(thigh)].rotation = Eigen::AngleAxisf(0.4f, side);
  pose.locals[std::size_t(shin)].rotation = Eigen::AngleAxisf(-0.6f, side);
  const Eigen::Vector3f shownFoot = pivotOf(rig, pose, foot), shownKnee = pivotOf(rig, pose, shin);
  rig.ikChains.push_back(makeIkChain(rig, foot, globalTransforms(rig, pose)));
  validateRig(rig, hard.name);
  const float legLength = (rig.handles[std::size_t(shin)].pivot() - rig.handles[std::size_t(thigh)].pivot()).norm() +
                          (rig.handles[std::size_t(foot)].pivot() - rig.handles[std::size_t(shin)].pivot()).norm();
  Pose kept = pose;
  solveIk(rig, restIkControls(rig), kept);
  // Floats far from the origin (the "far" variant) round at a few ulps of the position.
  const float rounding = 8.0f * std::numeric_limits<float>::epsilon() * shownFoot.norm();
  EXPECT_LT((pivotOf(rig, kept, foot) - shownFoot).norm(), 1e-4f * legLength + rounding) << "adding the chain moved the foot";
  EXPECT_LT((pivotOf(rig, kept, shin) - shownKnee).norm(), 1e-3f * legLength + rounding) << "adding the chain moved the knee";

  // Lift the foot by a fifth of the leg along the mesh's up (Z or X for the turned variants).
  std::vector<IkControls> controls = restIkControls(rig);
  const Eigen::Vector3f target = shownFoot + 0.2f * legLength * hard.up;
  const IkChain& chain = rig.ikChains[0];
  const int space = chain.targetParent.empty() ? -1 : rig.find(chain.targetParent);
  controls[0].targetOffset = ikOffsetFor(space, chain.target, globalTransforms(rig, pose), target);
  Pose lifted = pose;
  solveIk(rig, controls, lifted);
  const Eigen::Vector3f hip = pivotOf(rig, lifted, thigh), knee = pivotOf(rig, lifted, shin), ankle = pivotOf(rig, lifted, foot);
  EXPECT_LT((ankle - target).norm(), 1e-3f * legLength) << "the foot did not reach its target";
  EXPECT_NEAR((knee - hip).norm(), (shownKnee - pivotOf(rig, pose, thigh)).norm(), 1e-3f * legLength);
  EXPECT_NEAR((ankle - knee).norm(), (shownFoot - shownKnee).norm(), 1e-3f * legLength);
  // The knee stays on the side it was bent to (toward the pole), not flipped behind the leg.
  const Eigen::Vector3f line = (ankle - hip).normalized();
  const Eigen::Vector3f bend = (knee - hip) - (knee - hip).dot(line) * line;
  const Eigen::Vector3f shownLine = (shownFoot - pivotOf(rig, pose, thigh)).normalized();
  const Eigen::Vector3f shownBend =
      (shownKnee - pivotOf(rig, pose, thigh)) - (shownKnee - pivotOf(rig, pose, thigh)).dot(shownLine) * shownLine;
  EXPECT_GT(bend.dot(shownBend), 0.0f) << "the knee flipped";
  const auto posed = deformMesh(hard.mesh, rig, lifted);
  for (const Eigen::Vector3f& p : posed) ASSERT_TRUE(p.allFinite());
}

void runCorpusCase(const test::HardMesh& hard, const Rig& templ, const std::filesystem::path& dir, bool exportIt) {
  SCOPED_TRACE(hard.name);
  const CharacterAxes axes = detectCharacterAxes(hard.mesh);
  EXPECT_TRUE(upVector(axes.up).isApprox(hard.up)) << "detected " << upAxisName(axes.up);
  const OrientationReport orientation = analyzeOrientation(hard.mesh);
  EXPECT_EQ(orientation.orientation == SurfaceOrientation::InsideOut, hard.insideOut);

  FitOptions options;
  options.up = axes.up;
  const FitResult fit = fitRig(templ, hard.mesh, options);
  ASSERT_EQ(fit.chains.size(), rigChains(templ).size());
  if (hard.closed) {
    EXPECT_EQ(fit.failedChains(), 0);
  }
  // An independent check agrees with the report: no chain called placed is outside or in another's limb.
  const TriangleGrid grid(hard.mesh);
  const ShapeAnalysis shape = analyseShape(hard.mesh);
  const std::vector<ChainReport> again = checkRigChains(fit.rig, shape, grid);
  for (std::size_t i = 0; i < fit.chains.size(); ++i) {
    const ChainReport& reported = fit.chains[i];
    if (reported.status == ChainStatus::Failed) {
      EXPECT_FALSE(reported.problems.empty()) << reported.name;
      EXPECT_FALSE(reported.failedJoints.empty()) << reported.name;
      continue;
    }
    EXPECT_NE(again[i].status, ChainStatus::Failed) << reported.name << ": " << again[i].problems.front();
  }
  // Pose: bend the left forearm; the mesh moves and stays finite.
  const int forearm = fit.rig.find("forearm.L");
  ASSERT_GE(forearm, 0);
  Pose pose = Pose::rest(fit.rig.handles.size());
  pose.locals[forearm].rotation = Eigen::Quaternionf(Eigen::AngleAxisf(0.6f, Eigen::Vector3f::UnitX()));
  const auto posed = deformMesh(hard.mesh, fit.rig, pose);
  float moved = 0.0f;
  for (std::size_t v = 0; v < posed.size(); ++v) {
    ASSERT_TRUE(posed[v].allFinite());
    moved = std::max(moved, (posed[v] - hard.mesh.positions[v]).norm());
  }
  EXPECT_GT(moved, 0.01f * boundingBox(hard.mesh.positions).diagonal());
  if (hard.closed) checkLegIk(hard, fit.rig);
  if (exportIt) {
    const Deformer deformer(hard.mesh, fit.rig.deformationHandles());
    const auto path = dir / "corpus.glb";
    exportGltf(hard.mesh, deformer, fit.rig, test::swingClip(fit.rig, 6, 3), path);
    EXPECT_GT(std::filesystem::file_size(path), 1000u);
  }
}

}  // namespace

TEST(HardMeshCorpus, HumanVariantsFitPoseAndExport) {
  const Rig templ = loadRig(test::sourceDir() / "rigs" / "biped.json");
  const auto dir = test::scratchDir("hard_mesh_corpus_human");
  const Mesh base = loadMesh(test::sharedMesh("human_man.obj"));
  bool first = true;
  for (const test::HardMesh& hard : test::hardMeshes("human", base)) {
    runCorpusCase(hard, templ, dir, first);
    first = false;
  }
}

TEST(HardMeshCorpus, FigureVariantsFitAndPose) {
  const Rig templ = loadRig(test::sourceDir() / "rigs" / "biped.json");
  const auto dir = test::scratchDir("hard_mesh_corpus_figure");
  FigureOptions figure;
  figure.resolution = 80;
  const Mesh base = makeFigure(figure);
  for (const test::HardMesh& hard : test::hardMeshes("figure", base)) runCorpusCase(hard, templ, dir, false);
}

TEST(HardMeshCorpus, SubdividedTo500kVertices) {
  if (!std::getenv("POSEMLS_LARGE_TESTS")) GTEST_SKIP() << "set POSEMLS_LARGE_TESTS=1";
  const Rig templ = loadRig(test::sourceDir() / "rigs" / "biped.json");
  Mesh mesh = loadMesh(test::sharedMesh("armadillo_14k.obj"));
  while (mesh.positions.size() < 500000) mesh = test::subdivided(mesh);
  runCorpusCase({"armadillo subdivided", test::turnedUp(mesh, Eigen::Vector3f::UnitZ()), Eigen::Vector3f::UnitZ(), false, true},
                templ, test::scratchDir("hard_mesh_corpus_large"), false);
}
