// The window and files other programs touch (issue 19): a project changed on disk while
// open asks to reload or keep (nothing is lost without asking), a save asks before
// overwriting a change it has not shown; hostile project files (a mesh that is /dev/zero
// or a FIFO, a project that is /dev/zero, a 100,000-deep rig, a rig whose numbers
// overflow) give a message quickly and never a crash or a blank view.

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <QFile>
#include <fstream>
#include <nlohmann/json.hpp>

#include "actions/project_actions.h"
#include "document/display_state.h"
#include "gui_test_support.h"
#include "posemls/animation/animation.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "posing_fixture.h"
#include "test_handles.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

namespace fs = std::filesystem;

class DiskChanges : public test::WindowFixture {
 protected:
  void SetUp() override {
    WindowFixture::SetUp();
    window_.setDiskChangeQuestion([this](const QString& text) {
      questions_ << text;
      return answer_;
    });
    dir_ = test::scratchDir(std::string("gui_disk_") + testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  /// A bar and a two-bone rig in a project file; returns its path.
  fs::path writeProject(const std::string& name = "bar.posemls") {
    saveMesh(test::barMesh(2.0f, 0.2f, 16), dir_ / "bar.obj");
    Rig rig;
    rig.name = "bar";
    rig.handles = {test::bone("root", {-1, 0, 0}, {0, 0, 0}, -1), test::bone("tip", {0, 0, 0}, {1, 0, 0}, 0)};
    const fs::path path = dir_ / name;
    saveProject(newProject(dir_ / "bar.obj", rig, path), path);
    return path;
  }
  /// What another program does: a key added to the project file on disk.
  void addKeyOnDisk(const fs::path& path, double frame) {
    Project p = loadProject(path);
    insertKey(p.clip(), "tip", TranslationKey{frame, Eigen::Vector3f(0, 0.5f, 0), Interpolation::Linear});
    saveProject(p, path);
  }
  std::size_t keysOf(const Clip& clip) const {
    const auto it = clip.tracks.find("tip");
    return it == clip.tracks.end() ? 0 : it->second.translation.size();
  }
  bool waitForQuestion(int ms = 5000) {
    return QTest::qWaitFor([&] { return !questions_.isEmpty(); }, ms);
  }
  /// The error the window reported naming `file`, from the input gate: the file was
  /// refused before a byte of it was read (so neither /dev/zero nor a silent FIFO can keep
  /// the window waiting); clears the errors.
  void expectRefusedUnread(const std::string& file) {
    ASSERT_FALSE(errors_.isEmpty()) << "a message for " << file;
    const std::string all = errors_.join("\n").toStdString();
    EXPECT_NE(all.find(file), std::string::npos) << all;
    EXPECT_NE(all.find("not a regular file"), std::string::npos) << "refused by the gate, unread: " << all;
    errors_.clear();
  }

  fs::path dir_;
  QStringList questions_;
  DiskChangeAnswer answer_ = DiskChangeAnswer::Reload;
};

TEST_F(DiskChanges, AChangeOnDiskAsksAndReloadShowsIt) {
  const fs::path path = writeProject();
  ASSERT_TRUE(window_.openFile(QString::fromStdString(path.string())));
  ASSERT_EQ(keysOf(document().project()->clip()), 0u);
  addKeyOnDisk(path, 10);
  ASSERT_TRUE(waitForQuestion()) << "the window noticed the other program's save";
  EXPECT_TRUE(questions_[0].contains("bar.posemls")) << questions_[0].toStdString();
  EXPECT_TRUE(questions_[0].contains("changed by another program")) << questions_[0].toStdString();
  // The reload reads on a worker: under load it may land a moment after the answer.
  EXPECT_TRUE(QTest::qWaitFor([&] { return keysOf(document().project()->clip()) == 1u; }, 5000))
      << "reloaded: the other program's key is there";
  EXPECT_TRUE(document().undoStack()->isClean());
  // Our own save is not someone else's change.
  questions_.clear();
  ASSERT_TRUE(window_.projectActions().save());
  QTest::qWait(400);
  EXPECT_TRUE(questions_.isEmpty()) << questions_.join("\n").toStdString();
}

TEST_F(DiskChanges, KeepMyVersionKeepsItAndTheNextSaveWritesIt) {
  const fs::path path = writeProject();
  ASSERT_TRUE(window_.openFile(QString::fromStdString(path.string())));
  answer_ = DiskChangeAnswer::KeepMine;
  addKeyOnDisk(path, 10);
  ASSERT_TRUE(waitForQuestion());
  EXPECT_EQ(keysOf(document().project()->clip()), 0u) << "kept: the window's version";
  EXPECT_FALSE(document().undoStack()->isClean()) << "and it differs from the disk: unsaved";
  questions_.clear();
  ASSERT_TRUE(window_.projectActions().save()) << "chosen already: no second question";
  EXPECT_TRUE(questions_.isEmpty());
  EXPECT_EQ(keysOf(loadProject(path).clip()), 0u);
}

TEST_F(DiskChanges, ASaveAsksBeforeOverwritingAChangeNotShownYet) {
  const fs::path path = writeProject();
  ASSERT_TRUE(window_.openFile(QString::fromStdString(path.string())));
  // The other program writes and the user presses Ctrl+S before the window heard of it.
  addKeyOnDisk(path, 12);
  answer_ = DiskChangeAnswer::Reload;
  viewport().setFocus();
  QTest::keyClick(&viewport(), Qt::Key_S, Qt::ControlModifier);
  ASSERT_FALSE(questions_.isEmpty()) << "Ctrl+S asked";
  EXPECT_TRUE(questions_[0].contains("Overwrite it")) << questions_[0].toStdString();
  EXPECT_EQ(keysOf(loadProject(path).clip()), 1u) << "the other program's key survived";
  EXPECT_EQ(keysOf(document().project()->clip()), 1u) << "and is shown";
}

TEST_F(DiskChanges, HostileProjectFilesAreRefusedUnread) {
  const fs::path good = writeProject();
  ASSERT_TRUE(window_.openFile(QString::fromStdString(good.string())));
  const auto withMesh = [&](const std::string& meshPath, const std::string& name) {
    auto doc = nlohmann::json::parse(std::ifstream(good));
    doc["mesh"]["path"] = meshPath;
    std::ofstream(dir_ / name) << doc.dump();
    return QString::fromStdString((dir_ / name).string());
  };
  window_.setMeshProblemQuestion([](const ProjectMeshCheck&) {
    return MeshProblemAnswer{MeshProblemAnswer::Choice::OpenAnyway, {}};
  });
  // The project's mesh is /dev/zero, then a FIFO nobody writes to.
  EXPECT_FALSE(window_.openFile(withMesh("/dev/zero", "zero_mesh.posemls")));
  expectRefusedUnread("/dev/zero");
  const fs::path fifo = dir_ / "mesh.obj.fifo";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_FALSE(window_.openFile(withMesh(fifo.string(), "fifo_mesh.posemls")));
  expectRefusedUnread("mesh.obj.fifo");
  // The project itself is /dev/zero (a link named .posemls).
  const fs::path zeroProject = dir_ / "zero.posemls";
  fs::remove(zeroProject);
  fs::create_symlink("/dev/zero", zeroProject);
  EXPECT_FALSE(window_.openFile(QString::fromStdString(zeroProject.string())));
  expectRefusedUnread("zero.posemls");
  EXPECT_FALSE(document().rig().handles.empty()) << "the open project is still there";
}

TEST_F(DiskChanges, ADeepRigAndAnOverflowingRigAreRefusedOrShownAtRest) {
  const fs::path good = writeProject();
  ASSERT_TRUE(window_.openFile(QString::fromStdString(good.string())));
  // 100,000 handles each the child of the previous: past the documented limits, a message.
  auto doc = nlohmann::json::parse(std::ifstream(good));
  nlohmann::json handles = nlohmann::json::array();
  for (int i = 0; i < 100000; ++i)
    handles.push_back({{"name", "h" + std::to_string(i)},
                       {"type", "ellipsoid"},
                       {"head", {0.0, 0.0, i * 1e-5}},
                       {"tail", {0.0, 0.0, (i + 1) * 1e-5}},
                       {"radius", 0.1},
                       {"parent", i == 0 ? nlohmann::json(nullptr) : nlohmann::json("h" + std::to_string(i - 1))}});
  doc["rig"]["handles"] = handles;
  doc["clips"][0]["tracks"] = nlohmann::json::object();
  std::ofstream(dir_ / "deep.posemls") << doc.dump();
  EXPECT_FALSE(window_.openFile(QString::fromStdString((dir_ / "deep.posemls").string())));
  ASSERT_FALSE(errors_.isEmpty());
  EXPECT_TRUE(errors_.join("\n").contains("limit")) << errors_.join("\n").toStdString();
  errors_.clear();

  // A bone whose radius is 1e38: the deformation overflows; the view shows the rest mesh
  // and a message naming the handle instead of drawing nothing.
  auto overflow = nlohmann::json::parse(std::ifstream(good));
  overflow["rig"]["handles"][1]["radius"] = 1e38;
  overflow["clips"][0]["tracks"] =
      nlohmann::json::parse(R"({"tip": {"translation": [{"frame": 0, "interpolation": "linear", "value": [0, 1, 0]}]}})");
  std::ofstream(dir_ / "overflow.posemls") << overflow.dump();
  const bool opened = window_.openFile(QString::fromStdString((dir_ / "overflow.posemls").string()));
  ASSERT_TRUE(waitForWeights());
  QApplication::processEvents();
  if (opened) {
    for (const Eigen::Vector3f& p : document().display().positions()) ASSERT_TRUE(p.allFinite()) << "never a NaN on screen";
  }
  ASSERT_FALSE(errors_.isEmpty()) << "a message, not a silent blank view";
  EXPECT_TRUE(errors_.join("\n").contains("tip") || errors_.join("\n").contains("radius")) << errors_.join("\n").toStdString();
  errors_.clear();
}

}  // namespace
}  // namespace posemls::ui
