// Project files: round trips with identical evaluation, every error, atomic saves, and a
// changed or missing mesh reported rather than silently used.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "posemls/animation/pose_evaluation.h"
#include "posemls/base/atomic_file.h"
#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformer.h"
#include "posemls/project/project.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

std::string readAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct Fixture {
  std::filesystem::path dir, mesh, project;
  Project p;
};

Fixture barProject(const std::string& name) {
  Fixture f;
  f.dir = test::scratchDir(name);
  f.mesh = f.dir / "bar.obj";
  f.project = f.dir / "bar.posemls";
  saveMesh(test::barMesh(4.0f, 0.25f, 30), f.mesh);
  Rig rig;
  rig.name = "bar";
  rig.handles.push_back(
      RigHandle{{.name = "left", .type = HandleType::Ellipsoid, .head = {0, 0, 0}, .tail = {2, 0, 0}, .radius = 0.2f}});
  rig.handles.push_back(
      RigHandle{{.name = "right", .type = HandleType::Ellipsoid, .head = {2, 0, 0}, .tail = {4, 0, 0}, .radius = 0.2f}, 0});
  f.p = newProject(f.mesh, rig, f.project);
  f.p.deformation.mode = TransformMode::Similarity;
  f.p.deformation.weights.alpha = 1.5f;
  Clip& clip = f.p.clip();
  clip.loop = true;
  insertKey(clip, "right", RotationKey{0, Eigen::Quaternionf::Identity(), Interpolation::Bezier});
  insertKey(clip, "right",
            RotationKey{30, Eigen::Quaternionf(Eigen::AngleAxisf(1.2f, Eigen::Vector3f::UnitZ())), Interpolation::Linear});
  insertKey(clip, "left", TranslationKey{10, {0, 0.3f, 0}, Interpolation::Constant});
  insertKey(clip, "right", ScaleKey{20, {1.2f, 0.9f}, Interpolation::Bezier});
  f.p.currentFrame = 12.5;
  f.p.view.yawDegrees = 77;
  f.p.view.wireframe = true;
  return f;
}

TEST(Project, NewProjectTakesTheRigsSettingsAsItsDeformation) {
  Fixture f = barProject("project_rig_settings");
  Rig rig = f.p.rig;
  rig.settings.alpha = 3.5f;
  rig.settings.distance = DistanceType::Topological;
  const Project fresh = newProject(f.mesh, rig, f.project);
  EXPECT_FLOAT_EQ(fresh.deformation.weights.alpha, 3.5f);
  EXPECT_EQ(fresh.deformation.weights.distance, DistanceType::Topological);
  EXPECT_EQ(fresh.deformation.mode, DeformOptions{}.mode);
  const Project figureProject = newProject(rig);  // the CLI's and the GUI's mesh-less start
  EXPECT_FLOAT_EQ(figureProject.deformation.weights.alpha, 3.5f);
  ASSERT_EQ(figureProject.clips.size(), 1u);
  EXPECT_EQ(figureProject.clip().name, "action");
}

TEST(Project, ItsDeformationBlockWinsOverTheRigsSettingsFieldByField) {
  Fixture f = barProject("project_settings_owner");
  f.p.rig.settings.alpha = 3.5f;
  f.p.rig.settings.distance = DistanceType::Topological;
  f.p.deformation.weights.alpha = 1.25f;
  f.p.deformation.weights.distance = DistanceType::Euclidean;
  saveProject(f.p, f.project);
  const Project stored = loadProject(f.project);
  EXPECT_FLOAT_EQ(stored.deformation.weights.alpha, 1.25f);  // the project's own values
  EXPECT_EQ(stored.deformation.weights.distance, DistanceType::Euclidean);

  nlohmann::json doc = nlohmann::json::parse(readAll(f.project));
  doc["deformation"].erase("alpha");  // left out: the rig's settings fill it in
  writeFileAtomically(f.project, doc.dump());
  const Project partial = loadProject(f.project);
  EXPECT_FLOAT_EQ(partial.deformation.weights.alpha, 3.5f);
  EXPECT_EQ(partial.deformation.weights.distance, DistanceType::Euclidean);
  EXPECT_EQ(partial.deformation.mode, TransformMode::Similarity);
}

// The bar's second bone turned 1 radian about `axis`: the opened project deforms exactly
// as `same` and not as `other`.
void expectDeformsAsAndNotAs(const Mesh& mesh, const Project& opened, const Eigen::Vector3f& axis, const DeformOptions& same,
                             const DeformOptions& other) {
  Pose pose = Pose::rest(2);
  pose.locals[1].rotation = Eigen::AngleAxisf(1.0f, axis);
  const auto deformed = deformMesh(mesh, opened.rig, pose, opened.deformation);
  EXPECT_EQ(deformed, deformMesh(mesh, opened.rig, pose, same));
  EXPECT_NE(deformed, deformMesh(mesh, opened.rig, pose, other));
}

TEST(Project, AProjectSavedBeforeTheSurfaceFalloffOpensUnchanged) {
  Fixture f = barProject("project_old_falloff");
  EXPECT_EQ(f.p.deformation.weights.falloff, kDeformationDefaults.falloff);  // a new project: the default
  f.p.deformation.weights.falloff = Falloff::Surface;
  EXPECT_FLOAT_EQ(f.p.deformation.frameWeight, kDeformationDefaults.frameWeight);
  f.p.deformation.weights.band = 0.6f;
  saveProject(f.p, f.project);
  nlohmann::json doc = nlohmann::json::parse(readAll(f.project));
  EXPECT_EQ(doc["deformation"]["falloff"], "surface");
  EXPECT_FLOAT_EQ(loadProject(f.project).deformation.weights.band, 0.6f);

  // What a project of the previous release stored: its settings, no falloff or band.
  doc["deformation"] = {{"mode", "rigid"}, {"distance", "euclidean"}, {"alpha", 2}, {"frameWeight", 1}};
  writeFileAtomically(f.project, doc.dump());
  const Project old = loadProject(f.project);
  EXPECT_EQ(old.deformation.weights.falloff, Falloff::Focal);
  EXPECT_FLOAT_EQ(old.deformation.weights.alpha, 2.0f);
  EXPECT_FLOAT_EQ(old.deformation.frameWeight, 1.0f);
  // It deforms exactly as the old default did, and saving keeps it that way.
  DeformOptions previous;
  previous.weights.falloff = Falloff::Focal;
  previous.weights.alpha = 2.0f;
  previous.frameWeight = 1.0f;
  previous.weights.reach = 0.0f;
  DeformOptions surface = previous;
  surface.weights.falloff = Falloff::Surface;
  expectDeformsAsAndNotAs(loadMesh(f.mesh), old, Eigen::Vector3f::UnitZ(), previous, surface);
  saveProject(old, f.project);
  EXPECT_EQ(nlohmann::json::parse(readAll(f.project))["deformation"]["falloff"], "focal");
  EXPECT_EQ(loadProject(f.project).deformation.weights.falloff, Falloff::Focal);

  // One that stored only its mode, or no block: the rest are the defaults of its time
  // (focal, alpha 2, frame weight 1), not today's (surface, alpha 4, frame weight 4).
  doc["deformation"] = {{"mode", "similarity"}};
  writeFileAtomically(f.project, doc.dump());
  const Project modeOnly = loadProject(f.project);
  EXPECT_EQ(modeOnly.deformation.mode, TransformMode::Similarity);
  EXPECT_EQ(modeOnly.deformation.weights.falloff, Falloff::Focal);
  EXPECT_FLOAT_EQ(modeOnly.deformation.weights.alpha, 2.0f);
  EXPECT_FLOAT_EQ(modeOnly.deformation.frameWeight, 1.0f);
  doc.erase("deformation");
  writeFileAtomically(f.project, doc.dump());
  const Project noBlock = loadProject(f.project);
  EXPECT_EQ(noBlock.deformation.weights.falloff, Falloff::Focal);
  EXPECT_FLOAT_EQ(noBlock.deformation.weights.alpha, 2.0f);
  EXPECT_FLOAT_EQ(noBlock.deformation.frameWeight, 1.0f);
  EXPECT_NE(kDeformationDefaults.falloff, Falloff::Focal);  // so the test tells them apart
}

TEST(Project, BoneHeatAndTheCutoffRoundTripAndAProjectWithoutACutoffKeepsEveryWeight) {
  Fixture f = barProject("project_heat_cutoff");
  EXPECT_FLOAT_EQ(f.p.deformation.weights.cutoff, 0.0f);  // a new project: no cutoff
  f.p.deformation.weights.falloff = Falloff::Heat;
  f.p.deformation.weights.cutoff = 0.025f;
  saveProject(f.p, f.project);
  nlohmann::json doc = nlohmann::json::parse(readAll(f.project));
  EXPECT_EQ(doc["deformation"]["falloff"].get<std::string>(), "heat");
  EXPECT_FLOAT_EQ(doc["deformation"]["cutoff"].get<float>(), 0.025f);
  const Project back = loadProject(f.project);
  EXPECT_EQ(back.deformation.weights.falloff, Falloff::Heat);
  EXPECT_FLOAT_EQ(back.deformation.weights.cutoff, 0.025f);

  // Saved before the cutoff: opens with none.
  doc["deformation"].erase("cutoff");
  writeFileAtomically(f.project, doc.dump());
  EXPECT_FLOAT_EQ(loadProject(f.project).deformation.weights.cutoff, 0.0f);

  for (const double bad : {-0.1, 0.5, 2.0}) {
    doc["deformation"]["cutoff"] = bad;
    writeFileAtomically(f.project, doc.dump());
    try {
      loadProject(f.project);
      ADD_FAILURE() << "a cutoff of " << bad << " loaded";
    } catch (const ProjectError& e) {
      EXPECT_NE(std::string(e.what()).find("field 'deformation.cutoff': must be >= 0 and < 0.5"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Project, TheReachRoundTripsAndAProjectWithoutOneOpensWithThePapersPointPairs) {
  Fixture f = barProject("project_old_reach");
  EXPECT_FLOAT_EQ(f.p.deformation.weights.reach, kDeformationDefaults.reach);  // a new project: the default
  f.p.deformation.weights.reach = 3.5f;
  saveProject(f.p, f.project);
  nlohmann::json doc = nlohmann::json::parse(readAll(f.project));
  EXPECT_FLOAT_EQ(doc["deformation"]["reach"].get<float>(), 3.5f);
  EXPECT_FLOAT_EQ(loadProject(f.project).deformation.weights.reach, 3.5f);

  // The surface falloff's first release stored its block without a reach: it opens with 0,
  // whatever today's default, deforms as it did, and keeps 0 when saved again.
  doc["deformation"].erase("reach");
  writeFileAtomically(f.project, doc.dump());
  const Project old = loadProject(f.project);
  EXPECT_EQ(old.deformation.weights.falloff, Falloff::Surface);
  EXPECT_FLOAT_EQ(old.deformation.weights.reach, 0.0f);
  DeformOptions before = old.deformation;
  before.weights.reach = 0.0f;
  DeformOptions today = before;
  today.weights.reach = 3.5f;
  expectDeformsAsAndNotAs(loadMesh(f.mesh), old, Eigen::Vector3f::UnitX(), before, today);
  saveProject(old, f.project);
  EXPECT_FLOAT_EQ(nlohmann::json::parse(readAll(f.project))["deformation"]["reach"].get<float>(), 0.0f);

  doc["deformation"]["reach"] = -1;
  writeFileAtomically(f.project, doc.dump());
  try {
    loadProject(f.project);
    FAIL() << "a negative reach loaded";
  } catch (const ProjectError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'deformation.reach': must be >= 0"), std::string::npos) << e.what();
  }
}

TEST(Project, RoundTripGivesIdenticalEvaluation) {
  Fixture f = barProject("project_roundtrip");
  saveProject(f.p, f.project);
  const Project again = loadProject(f.project);
  EXPECT_EQ(again.mesh.path, "bar.obj");
  EXPECT_EQ(again.mesh.contentHash, f.p.mesh.contentHash);
  EXPECT_EQ(again.deformation.mode, TransformMode::Similarity);
  EXPECT_FLOAT_EQ(again.deformation.weights.alpha, 1.5f);
  EXPECT_DOUBLE_EQ(again.currentFrame, 12.5);
  EXPECT_FLOAT_EQ(again.view.yawDegrees, 77);
  EXPECT_TRUE(again.view.wireframe);
  ASSERT_EQ(again.rig.handles.size(), 2u);

  const Mesh mesh = loadProjectMesh(again, f.project);
  const Deformer a(mesh, f.p.rig.deformationHandles(), f.p.deformation),
      b(mesh, again.rig.deformationHandles(), again.deformation);
  std::vector<Eigen::Vector3f> pa(mesh.vertexCount()), pb(mesh.vertexCount());
  for (double frame : {0.0, 7.0, 10.0, 15.5, 30.0, 75.0}) {
    evaluateFrame(a, f.p.rig, f.p.clip(), frame, pa);
    evaluateFrame(b, again.rig, again.clip(), frame, pb);
    EXPECT_EQ(pa, pb) << "frame " << frame;
  }
  // Saving what was loaded gives the same bytes: nothing is lost or reordered.
  saveProject(again, f.dir / "again.posemls");
  EXPECT_EQ(readAll(f.project), readAll(f.dir / "again.posemls"));
}

TEST(Project, BundledFigureNeedsNoFile) {
  Project p;
  p.mesh.builtinFigure = true;
  p.mesh.figureResolution = 64;
  p.clips.push_back(Clip{});
  const auto path = test::scratchDir("project_figure") / "figure.posemls";
  saveProject(p, path);
  const Project again = loadProject(path);
  EXPECT_TRUE(again.mesh.builtinFigure);
  EXPECT_GT(loadProjectMesh(again, path).vertexCount(), 1000u);
}

TEST(Project, ChangedOrMissingMeshIsReported) {
  Fixture f = barProject("project_changed");
  saveProject(f.p, f.project);
  Mesh other = test::barMesh(4.0f, 0.3f, 30);
  saveMesh(other, f.mesh);
  try {
    loadProjectMesh(loadProject(f.project), f.project);
    FAIL() << "a changed mesh was used";
  } catch (const ProjectError& e) {
    EXPECT_NE(std::string(e.what()).find("project 'bar.posemls': mesh 'bar.obj': the file changed since the project was saved"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(loadProjectMesh(loadProject(f.project), f.project, true).vertexCount(), other.vertexCount());
  std::filesystem::remove(f.mesh);
  try {
    loadProjectMesh(loadProject(f.project), f.project);
    FAIL() << "a missing mesh was not reported";
  } catch (const ProjectError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh 'bar.obj': file not found"), std::string::npos) << e.what();
  }
}

std::string projectError(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  try {
    loadProject(path);
  } catch (const ProjectError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Project, BrokenFilesGiveErrorsNamingFileAndField) {
  Fixture f = barProject("project_errors");
  saveProject(f.p, f.project);
  const std::string good = readAll(f.project);
  const auto bad = f.dir / "bad.posemls";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return projectError(bad, t);
  };
  EXPECT_NE(projectError(bad, good.substr(0, good.size() / 2)).find("project 'bad.posemls': not valid JSON"), std::string::npos);
  EXPECT_NE(projectError(bad, "").find("project 'bad.posemls': not valid JSON"), std::string::npos);
  nlohmann::json newer = nlohmann::json::parse(good);
  newer["version"] = 9;
  EXPECT_NE(projectError(bad, newer.dump()).find("project 'bad.posemls': field 'version': version 9 is not supported"),
            std::string::npos);
  EXPECT_NE(with("posemls-project", "posemls-rig").find("field 'format': expected \"posemls-project\""), std::string::npos);
  EXPECT_NE(with("\"mode\": \"similarity\"", "\"mode\": \"wobbly\"").find("field 'deformation': unknown transform mode 'wobbly'"),
            std::string::npos);
  EXPECT_NE(with("\"clips\": [", "\"clops\": [").find("field 'clips': expected a non-empty array"), std::string::npos);
  EXPECT_NE(with("\"activeClip\": 0", "\"activeClip\": 3").find("field 'activeClip'"), std::string::npos);
  EXPECT_NE(with("\"wireframe\": true", "\"wireframe\": 3").find("view: field 'wireframe': expected true or false"),
            std::string::npos);
  EXPECT_NE(with("\"parent\": \"left\"", "\"parent\": \"lft\"").find("project 'bad.posemls': rig"), std::string::npos);
  EXPECT_NE(with("\"path\": \"bar.obj\"", "\"path\": 7").find("field 'path': expected a string"), std::string::npos);
  EXPECT_NE(projectError(f.dir / "missing.posemls", "").find("project 'missing.posemls'"), std::string::npos);
}

TEST(Project, FailedSaveLeavesThePreviousFileIntact) {
  Fixture f = barProject("project_atomic");
  saveProject(f.p, f.project);
  const std::string before = readAll(f.project);
  f.p.currentFrame = 44;
  for (std::size_t failAfter : {std::size_t(0), std::size_t(10), before.size() / 2}) {
    setWriteFaultForTesting(failAfter);
    EXPECT_THROW(saveProject(f.p, f.project), ProjectError);
    setWriteFaultForTesting(std::nullopt);
    EXPECT_EQ(readAll(f.project), before) << "fault after " << failAfter << " bytes";
  }
  for (const auto& entry : std::filesystem::directory_iterator(f.dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << "left behind " << entry.path();
  saveProject(f.p, f.project);
  EXPECT_DOUBLE_EQ(loadProject(f.project).currentFrame, 44.0);
}

}  // namespace
}  // namespace posemls
