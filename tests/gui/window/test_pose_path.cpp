// The one pose path through the real window: what the window exports is what the command
// line computes. An IK chain is added with Rig > Add IK Chain and its target dragged with
// the mouse (the drag's preview is the committed result), the project saved, and then at
// every baked frame the window's export, `posemls-cli export` of the saved project and
// the pose path (`posemls-cli sample` at a few of them) agree, for morph targets and for a
// skin; the onion skin's ghosts are the same pose path at their frames.

#include <gtest/gtest.h>

#include <QAction>
#include <QMenu>
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "actions/export_actions.h"
#include "cli_runner.h"
#include "common/eigen_qt.h"
#include "dialogs/export_dialog.h"
#include "document/display_state.h"
#include "gltf_playback.h"
#include "gltf_skin_playback.h"
#include "posemls/animation/bake.h"
#include "posemls/animation/pose_evaluation.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "posing_fixture.h"
#include "tools/ik_controls.h"
#include "viewport/onion_skin.h"

namespace posemls::ui {
namespace {

namespace fs = std::filesystem;

/// The saved project as the command line reads it: its mesh, rig, clip and a deformer.
struct SavedProject {
  Project project;
  Mesh mesh;
  std::unique_ptr<Deformer> deformer;
  double diagonal = 0.0;

  explicit SavedProject(const fs::path& path) : project(loadProject(path)), mesh(loadProjectMesh(project, path)) {
    deformer = std::make_unique<Deformer>(mesh, project.rig.deformationHandles(), project.deformation);
    diagonal = boundingBox(mesh.positions).diagonal();
  }
  /// The pose path at `frame`: what `posemls-cli sample` writes.
  std::vector<Eigen::Vector3f> at(double frame) const {
    std::vector<Eigen::Vector3f> out(mesh.vertexCount());
    evaluateFrame(*deformer, project.rig, project.clip(), frame, out);
    return out;
  }
};

/// An exported file played back: morph targets, or a skin.
struct Playback {
  bool skinned = false;
  tinygltf::Model model;  ///< the skin's playback reads it
  test::MorphPlayback morph;
  test::SkinnedPlayback skin;

  Playback(const fs::path& file, bool isSkinned) : skinned(isSkinned), model(test::loadGltfModel(file)) {
    if (skinned) skin = test::loadSkinnedPlayback(model);
    else
      morph = test::loadMorphPlayback(model);
  }
  std::vector<Eigen::Vector3f> at(double t) const { return skinned ? skin.positionsAt(t) : morph.positionsAt(t); }
};

class PosePath : public test::WindowFixture {
 protected:
  Eigen::Vector3f ikTarget() {
    for (const IkMarker& m : ikMarkers(document()))
      if (!m.ref.pole) return m.position;
    ADD_FAILURE() << "no target marker";
    return {};
  }

  /// Rig > Add IK Chain on the selected foot, clicked in the open menu, then the target
  /// dragged up and aside; checks that the last preview is what the release commits.
  void addIkChainAndDragItsTarget() {
    click(handlePixel(handle("foot.L")));
    QMenu* menu = window_.rigMenu();
    QAction* add = window_.findChild<QAction*>("addIkChainAction");
    ASSERT_TRUE(add && add->isEnabled());
    menu->popup(window_.mapToGlobal(QPoint(40, 40)));
    ASSERT_TRUE(QTest::qWaitForWindowExposed(menu));
    QTest::mouseClick(menu, Qt::LeftButton, Qt::NoModifier, menu->actionGeometry(add).center());
    QApplication::processEvents();
    ASSERT_EQ(document().rig().ikChains.size(), 1u);
    ASSERT_NE(document().deformer(), nullptr) << "a chain keeps the weights";

    const QPoint from = viewport().pixelOf(ikTarget()).toPoint(), to = from + QPoint(30, -45);
    QTest::mousePress(&viewport(), Qt::LeftButton, Qt::NoModifier, from);
    for (int i = 1; i <= 8; ++i) QTest::mouseMove(&viewport(), from + (to - from) * i / 8);
    const std::vector<Eigen::Vector3f> preview = document().display().positions();
    QTest::mouseRelease(&viewport(), Qt::LeftButton, Qt::NoModifier, to);
    QApplication::processEvents();
    ASSERT_TRUE(document().clip().tracks.count("foot.L.ik")) << "the drag keyed the target";
    EXPECT_LT(test::maxDistance(preview, document().display().positions()), 1e-6 * diagonal())
        << "the drag's preview is the committed result";
  }

  double diagonal() { return boundingBox(document().restMesh().positions).diagonal(); }

  /// The window's export of `options` to `file`, through File > Export glTF.
  ExportReport exportFromWindow(const GltfExportOptions& options, const fs::path& file) {
    window_.exports().exportGltfAction()->trigger();
    ExportDialog* dialog = window_.exports().exportDialog();
    EXPECT_NE(dialog, nullptr);
    if (!dialog) return {};
    dialog->setOptions(options);
    dialog->setPath(toQString(file));
    dialog->startExport();
    EXPECT_TRUE(QTest::qWaitFor([&] { return !dialog->exporting(); }, 120000));
    const ExportReport report = dialog->lastReport().value_or(ExportReport{});
    EXPECT_TRUE(dialog->lastReport()) << dialog->lastError().toStdString();
    dialog->close();
    EXPECT_TRUE(QTest::qWaitFor([&] { return window_.exports().exportDialog() == nullptr; }, 5000)) << "closed and gone";
    return report;
  }

  /// At every baked frame the window's file plays as the CLI's (1e-6 of the diagonal) and
  /// as the pose path (within the file's own encoding error); `sample` at three frames is
  /// the pose path.
  void expectTheSameEverywhere(const fs::path& project, const GltfExportOptions& options, const std::string& flags,
                               const std::string& name) {
    const fs::path dir = project.parent_path();
    const fs::path windowFile = dir / (name + "_window.glb"), cliFile = dir / (name + "_cli.glb");
    const ExportReport report = exportFromWindow(options, windowFile);
    const test::CliResult cli = test::runCli("export '" + project.string() + "' -o '" + cliFile.string() + "' " + flags);
    ASSERT_EQ(cli.exitCode, 0) << cli.output;

    const SavedProject saved(project);
    const Clip& clip = saved.project.clip();
    const std::vector<double> frames = bakeFrames(clip, report.frameStep);
    ASSERT_EQ(frames.size(), report.frames);
    const Playback fromWindow(windowFile, options.skin.enabled), fromCli(cliFile, options.skin.enabled);
    double worstFiles = 0.0, worstPath = 0.0;
    for (double frame : frames) {
      const double t = (frame - clip.startFrame) / clip.fps;
      const auto played = fromWindow.at(t);
      worstFiles = std::max(worstFiles, test::maxDistance(played, fromCli.at(t)));
      worstPath = std::max(worstPath, test::maxDistance(played, saved.at(frame)));
    }
    EXPECT_LE(worstFiles, 1e-6 * saved.diagonal) << name << ": the window's file and the CLI's";
    EXPECT_LE(worstPath, report.maxError + 1e-6 * saved.diagonal) << name << ": the window's file and the pose path";

    for (double frame : {frames.front(), frames[frames.size() / 2], frames.back()}) {
      const fs::path sampled = dir / (name + "_sample.obj");
      const test::CliResult sample =
          test::runCli("sample '" + project.string() + "' --frame " + std::to_string(frame) + " -o '" + sampled.string() + "'");
      ASSERT_EQ(sample.exitCode, 0) << sample.output;
      EXPECT_LE(test::maxDistance(loadMesh(sampled).positions, saved.at(frame)), 1e-6 * saved.diagonal)
          << "sample at frame " << frame;
    }
  }

  void expectBothEncodings(const fs::path& project) {
    GltfExportOptions perFrame;
    perFrame.targets = TargetEncoding::PerFrame;
    expectTheSameEverywhere(project, perFrame, "--targets per-frame", "morph");
    GltfExportOptions skin;
    skin.skin.enabled = true;
    skin.frameStep = 2;
    expectTheSameEverywhere(project, skin, "--skin --frame-step 2", "skin");
  }
};

TEST_F(PosePath, AnIkChainAddedInTheWindowIsInEveryExportAndInTheCommandLine) {
  openExample();
  ASSERT_TRUE(waitForWeights());
  addIkChainAndDragItsTarget();
  if (HasFatalFailure()) return;
  const fs::path project = test::scratchDir("gui_pose_path_ik") / "shot.posemls";
  document().saveAs(toQString(project));
  expectBothEncodings(project);
}

TEST_F(PosePath, TheArmadilloExampleExportsAsTheCommandLineSamplesIt) {
  const fs::path example = fs::path(POSEMLS_SOURCE_DIR) / "examples" / "02_armadillo_pose" / "armadillo_pose.posemls";
  if (!fs::exists(fs::path(POSEMLS_SOURCE_DIR) / ".." / "shared" / "meshes" / "armadillo.obj"))
    GTEST_SKIP() << "../shared/meshes/armadillo.obj is not there";
  const fs::path project = test::scratchDir("gui_pose_path_armadillo") / "armadillo_pose.posemls";
  ASSERT_TRUE(window_.openFile(toQString(example)));
  ASSERT_TRUE(waitForWeights());
  document().saveAs(toQString(project));  // the mesh is referenced from the new folder
  GltfExportOptions perFrame;
  perFrame.targets = TargetEncoding::PerFrame;
  perFrame.frameStep = 3;
  expectTheSameEverywhere(project, perFrame, "--targets per-frame --frame-step 3", "morph");
}

TEST_F(PosePath, GhostsAreThePosePathAtTheirFrames) {
  openExample();
  ASSERT_TRUE(waitForWeights());
  addIkChainAndDragItsTarget();
  if (HasFatalFailure()) return;
  viewport().setOnionSkin(true);
  viewport().grabFramebuffer();
  const OnionSkinCache& cache = viewport().onionSkinCache();
  ASSERT_GT(cache.size(), 0u);
  const fs::path project = test::scratchDir("gui_pose_path_ghosts") / "shot.posemls";
  document().saveAs(toQString(project));
  const SavedProject saved(project);
  const double now = document().currentFrame();
  for (double frame : OnionSkinCache::ghostFrames(now, 2, 1, document().clip().startFrame, document().clip().endFrame)) {
    const GhostShape* ghost = cache.cached(frame);
    ASSERT_NE(ghost, nullptr) << "frame " << frame << " was drawn";
    EXPECT_LE(test::maxDistance(ghost->positions, saved.at(frame)), 1e-6 * saved.diagonal) << "frame " << frame;
  }
}

}  // namespace
}  // namespace posemls::ui
