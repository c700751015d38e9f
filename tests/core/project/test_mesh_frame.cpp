// Tests of a project's working frame: the up axis and the winding flip stored in the
// project, applied on open, and changing them turns the rig and the keys with the mesh.

#include <gtest/gtest.h>

#include <fstream>

#include "hard_meshes.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_orientation.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/project/mesh_frame.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_fit.h"
#include "posemls/rig/rig_io.h"
#include "test_clips.h"
#include "test_paths.h"

using namespace posemls;

namespace {

const Mesh& human() {
  static const Mesh mesh = loadMesh(test::sharedMesh("human_man.obj"));
  return mesh;
}

/// The human as a scan might come: Z-up and mirrored (so wound inside-out), saved as OBJ.
std::filesystem::path zUpInsideOutHuman(const std::filesystem::path& dir) {
  const auto path = dir / "scan_zup.obj";
  saveMesh(test::mirroredX(test::turnedUp(human(), Eigen::Vector3f::UnitZ())), path);
  return path;
}

float height(const Mesh& mesh, int axis) {
  const BoundingBox box = boundingBox(mesh.positions);
  return box.max[axis] - box.min[axis];
}

}  // namespace

TEST(MeshFrame, NewProjectDetectsUpAndFlipAndOpensYUpOutward) {
  const auto dir = test::scratchDir("mesh_frame_new");
  const auto meshPath = zUpInsideOutHuman(dir);
  const Mesh file = loadMesh(meshPath);
  FitOptions fitOptions;
  fitOptions.up = UpAxis::PosZ;
  const FitResult fit = fitRig(loadRig(test::sourceDir() / "rigs" / "biped.json"), file, fitOptions);  // file frame
  const Project project = newProject(meshPath, fit.rig, dir / "scan.posemls");
  EXPECT_EQ(project.mesh.upAxis, UpAxis::PosZ);
  EXPECT_TRUE(project.mesh.flipWinding);

  saveProject(project, dir / "scan.posemls");
  const Project reopened = loadProject(dir / "scan.posemls");
  EXPECT_EQ(reopened.mesh.upAxis, UpAxis::PosZ);
  EXPECT_TRUE(reopened.mesh.flipWinding);
  const Mesh working = loadProjectMesh(reopened, dir / "scan.posemls");
  EXPECT_GT(height(working, 1), 2.0f * height(working, 2)) << "tall along +Y in the working frame";
  EXPECT_EQ(analyzeOrientation(working).orientation, SurfaceOrientation::Outward);
  // The rig came in the file's frame and lives in the working frame: still inside the mesh.
  const TriangleGrid grid(working);
  for (const RigHandle& h : reopened.rig.handles) {
    EXPECT_TRUE(grid.contains(h.head)) << h.name;
    EXPECT_TRUE(grid.contains(h.tail)) << h.name;
  }
  const Eigen::Vector3f head = reopened.rig.handles[reopened.rig.find("head")].tail;
  const Eigen::Vector3f foot = reopened.rig.handles[reopened.rig.find("foot.L")].tail;
  EXPECT_GT(head.y() - foot.y(), 0.5f * height(working, 1)) << "the head is above the feet";
}

TEST(MeshFrame, GivenUpAndFlipWinOverDetection) {
  const auto dir = test::scratchDir("mesh_frame_given");
  const auto meshPath = zUpInsideOutHuman(dir);
  const Project project = newProject(meshPath, Rig{}, dir / "p.posemls", UpAxis::PosY, false);
  EXPECT_EQ(project.mesh.upAxis, UpAxis::PosY);
  EXPECT_FALSE(project.mesh.flipWinding);
  const Mesh working = loadProjectMesh(project, dir / "p.posemls");
  EXPECT_EQ(working.positions, loadMesh(meshPath).positions) << "+Y without a flip is the file as it is";
}

TEST(MeshFrame, OldProjectsReadAsYUpAndBadFieldsAreNamed) {
  const auto dir = test::scratchDir("mesh_frame_json");
  saveMesh(human(), dir / "h.obj");
  Project project = newProject(dir / "h.obj", Rig{}, dir / "p.posemls");
  EXPECT_EQ(project.mesh.upAxis, UpAxis::PosY) << "the shared human stands on +Y";
  saveProject(project, dir / "p.posemls");
  std::string text;
  {
    std::ifstream in(dir / "p.posemls");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto replaceOnce = [](std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
  };
  const auto write = [&](const std::string& body) {
    std::ofstream(dir / "q.posemls", std::ios::binary) << body;
    return dir / "q.posemls";
  };
  // Without the fields (a project of the last release): +Y, no flip.
  std::string old = replaceOnce(text, "\"up\": \"+y\"", "\"upOld\": 1");
  old = replaceOnce(old, "\"flipWinding\": false", "\"flipOld\": 1");
  const Project read = loadProject(write(old));
  EXPECT_EQ(read.mesh.upAxis, UpAxis::PosY);
  EXPECT_FALSE(read.mesh.flipWinding);
  for (const auto& [bad, field] :
       {std::pair{replaceOnce(text, "\"up\": \"+y\"", "\"up\": \"up\""), "mesh.up"},
        std::pair{replaceOnce(text, "\"flipWinding\": false", "\"flipWinding\": 1"), "mesh.flipWinding"}}) {
    try {
      loadProject(write(bad));
      ADD_FAILURE() << "no error for a bad " << field;
    } catch (const ProjectError& e) {
      EXPECT_NE(std::string(e.what()).find("q.posemls"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(MeshFrame, ReframingTurnsTheRigAndKeysWithTheMesh) {
  // Posed in one frame, then the up axis changed: the deformed mesh is the same one, turned.
  const auto dir = test::scratchDir("mesh_frame_reframe");
  const auto meshPath = zUpInsideOutHuman(dir);
  Project project = newProject(meshPath, Rig{}, dir / "p.posemls");
  Mesh working = loadProjectMesh(project, dir / "p.posemls");
  project.rig = fitRig(loadRig(test::sourceDir() / "rigs" / "biped.json"), working).rig;
  project.clips.front() = test::swingClip(project.rig, 20, 7);
  project.view.target = {0.1f, 0.2f, 0.3f};
  std::vector<Eigen::Vector3f> before(working.vertexCount()), after(working.vertexCount());
  evaluateFrame(Deformer(working, project.rig.deformationHandles(), project.deformation), project.rig, project.clip(), 13.0,
                before);

  const Eigen::Matrix3f turn = reframeProject(project, working, MeshFrame{UpAxis::NegX, false});
  EXPECT_EQ(project.mesh.upAxis, UpAxis::NegX);
  EXPECT_FALSE(project.mesh.flipWinding);
  EXPECT_EQ(analyzeOrientation(working).orientation, SurfaceOrientation::InsideOut) << "the file's own winding again";
  EXPECT_TRUE((project.view.target - turn * Eigen::Vector3f(0.1f, 0.2f, 0.3f)).norm() < 1e-6f);
  // The same as opening the project afresh with the new frame.
  const Mesh reopened = loadProjectMesh(project, dir / "p.posemls");
  ASSERT_EQ(reopened.vertexCount(), working.vertexCount());
  for (std::size_t v = 0; v < working.vertexCount(); ++v)
    ASSERT_LT((reopened.positions[v] - working.positions[v]).norm(), 1e-5f) << v;
  Mesh outward = working;
  flipWinding(outward);  // the deformer does not care about winding; the comparison does not either
  evaluateFrame(Deformer(outward, project.rig.deformationHandles(), project.deformation), project.rig, project.clip(), 13.0,
                after);
  const float diagonal = boundingBox(working.positions).diagonal();
  float worst = 0.0f;
  for (std::size_t v = 0; v < before.size(); ++v) worst = std::max(worst, (turn * before[v] - after[v]).norm());
  EXPECT_LT(worst, 1e-4f * diagonal);
}
