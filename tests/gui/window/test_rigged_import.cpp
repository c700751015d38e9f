// A rigged glTF opened in the window (issue 35), as a person does it: File > Open on the
// shared CesiumMan asks whether to use its skeleton; yes gives its 19 bones as the rig
// and its walk as the clip, which the arrow keys step through after a dock had the focus;
// no opens the bare mesh.

#include <gtest/gtest.h>

#include "document/display_state.h"
#include "posing_fixture.h"
#include "test_paths.h"

namespace posemls::ui {
namespace {

class RiggedImport : public test::WindowFixture {
 protected:
  QString cesiumMan() { return toQString(test::sharedMesh("../anim/CesiumMan.gltf")); }
};

TEST_F(RiggedImport, OpeningARiggedGltfOffersItsSkeletonAndWalk) {
  if (!QFileInfo::exists(cesiumMan())) GTEST_SKIP() << "needs the shared CesiumMan";
  QString asked;
  window_.setSkinQuestion([&](const QString& text) {
    asked = text;
    return true;
  });
  ASSERT_TRUE(window_.openFile(cesiumMan()));
  EXPECT_TRUE(asked.startsWith("CesiumMan.gltf is rigged")) << asked.toStdString();
  ASSERT_EQ(document().rig().handles.size(), 19u);
  ASSERT_EQ(document().project()->clips.size(), 1u);
  EXPECT_EQ(document().project()->clip().name, "animation_0");
  EXPECT_EQ(document().project()->clip().endFrame, 60.0);
  ASSERT_TRUE(waitForWeights());

  useADockThenTheView();
  const double start = document().currentFrame();
  const std::vector<Eigen::Vector3f> before = document().display().positions();
  for (int i = 0; i < 10; ++i) keyToFocused(Qt::Key_Right);
  EXPECT_EQ(document().currentFrame(), start + 10.0) << "Right steps the walk a frame at a time";
  EXPECT_GT(maxMove(document().display().positions(), before), 0.05f) << "the walk moved the legs";
  EXPECT_EQ(document().display().positions().size(), 3273u) << "the file's own vertices";
}

TEST_F(RiggedImport, DecliningTheSkeletonOpensTheBareMesh) {
  if (!QFileInfo::exists(cesiumMan())) GTEST_SKIP() << "needs the shared CesiumMan";
  window_.setSkinQuestion([](const QString&) { return false; });
  ASSERT_TRUE(window_.openFile(cesiumMan()));
  EXPECT_TRUE(document().rig().handles.empty());
  EXPECT_EQ(document().restMesh().vertexCount(), 3273u);
  ASSERT_EQ(document().project()->clips.size(), 1u);
  EXPECT_TRUE(document().project()->clip().tracks.empty()) << "an empty clip, as for any mesh";
}

}  // namespace
}  // namespace posemls::ui
