// Hostile scene files in the window (issue 36): opening a glTF whose nodes are a chain
// 100,000 deep, or whose buffer URI leaves its folder, and importing a BVH 100,000 joints
// deep each show the error, and the document open before stays open and unchanged; so do
// the structure-aware fuzzer's kept glTF cases (tests/data/fuzz_regressions/gltf_scene),
// opened and imported as a motion.

#include <gtest/gtest.h>

#include <QUndoStack>
#include <filesystem>
#include <fstream>
#include <functional>

#include "actions/motion_actions.h"
#include "fuzz/fuzz_loaders.h"
#include "posing_fixture.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

namespace fs = std::filesystem;

class HostileFiles : public test::WindowFixture {};

TEST_F(HostileFiles, AHostileFileShowsItsErrorAndKeepsTheDocumentOpen) {
  openExample();
  const QString before = document().filePath();
  const std::size_t handles = document().rig().handles.size(), clips = document().project()->clips.size();
  ASSERT_GT(handles, 0u);
  const int steps = document().undoStack()->index();
  const auto dir = test::scratchDir("gui_hostile_files");
  fs::create_directories(dir / "model");
  // A triangle under a chain of 100,000 nodes.
  std::string nodes = R"({"children":[1]})";
  for (int n = 1; n < 100000; ++n) nodes += ",{" + (n + 1 < 100000 ? "\"children\":[" + std::to_string(n + 1) + "]" : std::string("\"mesh\":0")) + "}";
  const std::string triangle =
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"buffers":[{"byteLength":36,"uri":"URI"}],)"
      R"("bufferViews":[{"buffer":0,"byteLength":36}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}]})";
  const auto gltf = [&](const std::string& nodeList, const std::string& uri) {
    std::string text = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[)" + nodeList + "]," + triangle;
    text.replace(text.find("URI"), 3, uri);
    return text;
  };
  std::ofstream(dir / "deep.gltf") << gltf(nodes, "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA");
  std::ofstream(dir / "outside.bin") << std::string(36, '\0');
  std::ofstream(dir / "model" / "escape.gltf") << gltf(R"({"mesh":0})", "../outside.bin");
  std::string deepBvh = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  for (int i = 1; i < 100000; ++i) deepBvh += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  std::ofstream(dir / "deep.bvh") << deepBvh;

  const struct {
    std::function<bool()> attempt;
    const char* expected;
  } cases[] = {
      {[&] { return window_.openFile(toQString(dir / "deep.gltf")); }, "more than 1000 levels deep in the scene"},
      {[&] { return window_.openFile(toQString(dir / "model" / "escape.gltf")); }, "is outside the glTF's folder"},
      {[&] { return window_.motions().importMotion(toQString(dir / "deep.bvh")); }, "the hierarchy is more than 1000 joints deep"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.expected);
    errors_.clear();
    EXPECT_FALSE(c.attempt());
    ASSERT_EQ(errors_.size(), 1) << errors_.join("\n").toStdString();
    EXPECT_TRUE(errors_.front().contains(c.expected)) << errors_.front().toStdString();
    EXPECT_EQ(document().filePath(), before) << "the document open before stays open";
    EXPECT_EQ(document().rig().handles.size(), handles);
    EXPECT_EQ(document().project()->clips.size(), clips);
    EXPECT_EQ(document().undoStack()->index(), steps) << "no undo step";
  }
  errors_.clear();
}

TEST_F(HostileFiles, TheFuzzersKeptGltfScenesShowTheirErrorsAndKeepTheDocument) {
  openExample();
  const QString before = document().filePath();
  const std::size_t handles = document().rig().handles.size(), clips = document().project()->clips.size();
  const int steps = document().undoStack()->index();
  const fuzz::InputFolder folder(test::scratchDir("gui_hostile_scenes"));
  std::size_t cases = 0;
  for (const auto& entry : fs::directory_iterator(test::sourceDir() / "tests" / "data" / "fuzz_regressions" / "gltf_scene")) {
    if (entry.path().extension() != ".bin") continue;
    fs::path expectFile = entry.path();
    expectFile += ".expect";
    std::string expected;
    std::getline(std::ifstream(expectFile), expected);
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    const fs::path file = fuzz::writeGltfScene(folder, bytes);
    SCOPED_TRACE(entry.path().filename().string() + ": " + expected);
    ++cases;
    for (const bool asMotion : {false, true}) {
      errors_.clear();
      EXPECT_FALSE(asMotion ? window_.motions().importMotion(toQString(file)) : window_.openFile(toQString(file)));
      ASSERT_EQ(errors_.size(), 1) << errors_.join("\n").toStdString();
      EXPECT_TRUE(errors_.front().contains(QString::fromStdString(expected))) << errors_.front().toStdString();
      EXPECT_EQ(document().filePath(), before);
      EXPECT_EQ(document().rig().handles.size(), handles);
      EXPECT_EQ(document().project()->clips.size(), clips);
      EXPECT_EQ(document().undoStack()->index(), steps);
    }
  }
  EXPECT_GE(cases, 10u);
  errors_.clear();
}

}  // namespace
}  // namespace posemls::ui
