// The onion skin through the real window: off by default, set from the View menu, kept
// in the project's view settings; the ghosts drawn (the offscreen renderer's picture)
// are there, tinted blue before and green after, translucent; the cache poses each
// ghost once, keeps what a frame change still needs and is emptied by an edit.

#include <gtest/gtest.h>

#include <QAction>
#include <QTest>
#include <algorithm>
#include <cstdio>

#include "document/display_proxy.h"
#include "document/display_state.h"
#include "gui_test_support.h"
#include "posemls/animation/pose_evaluation.h"
#include "posing_fixture.h"
#include "test_paths.h"
#include "viewport/onion_skin.h"

namespace posemls::ui {
namespace {

class OnionSkin : public test::WindowFixture {
 protected:
  void SetUp() override {
    WindowFixture::SetUp();
    openExample();
    ASSERT_TRUE(waitForWeights());
  }
  QAction* action(const char* name) {
    auto* found = window_.findChild<QAction*>(name);
    EXPECT_NE(found, nullptr) << name;
    return found;
  }
};

// Pixels that changed from `plain` towards a tint: blue (before) or green (after).
struct Tinted {
  int blue = 0, green = 0;
  double blueShare = 0.0;  // mean share of the way from the plain pixel to full blue
};

Tinted tintedPixels(const QImage& plain, const QImage& onion) {
  Tinted t;
  for (int y = 0; y < plain.height(); ++y) {
    for (int x = 0; x < plain.width(); ++x) {
      const QRgb a = plain.pixel(x, y), b = onion.pixel(x, y);
      if (test::colorDistance(a, b) <= 12) continue;
      const int dr = qRed(b) - qRed(a), dg = qGreen(b) - qGreen(a), db = qBlue(b) - qBlue(a);
      if (db > dr + 10 && db > dg) {
        ++t.blue;
        t.blueShare += double(db) / double(std::max(255 - qBlue(a), 1));
      } else if (dg > dr + 10 && dg > db) {
        ++t.green;
      }
    }
  }
  if (t.blue > 0) t.blueShare /= t.blue;
  return t;
}

TEST_F(OnionSkin, IsOffByDefaultSetFromTheViewMenuAndSavedWithTheProject) {
  QAction* toggle = action("onionSkinAction");
  ASSERT_NE(toggle, nullptr);
  EXPECT_FALSE(toggle->isChecked());
  EXPECT_FALSE(viewport().onionSkin());
  EXPECT_EQ(viewport().onionSkinCache().posedCount(), 0) << "nothing is posed while it is off";
  toggle->trigger();
  action("onionFrames3Action")->trigger();
  action("onionStep5Action")->trigger();
  EXPECT_TRUE(viewport().onionSkin());
  EXPECT_EQ(viewport().onionFrames(), 3);
  EXPECT_EQ(viewport().onionStep(), 5);

  const auto dir = test::scratchDir("gui_onion_skin");
  const QString path = toQString(dir / "onion.posemls");
  document().setViewSettings(viewport().viewSettings());
  document().saveAs(path);
  toggle->trigger();
  action("onionFrames1Action")->trigger();
  ASSERT_TRUE(window_.openFile(path));
  EXPECT_TRUE(toggle->isChecked());
  EXPECT_EQ(viewport().onionFrames(), 3);
  EXPECT_TRUE(action("onionFrames3Action")->isChecked());
  EXPECT_EQ(viewport().onionStep(), 5);
}

TEST_F(OnionSkin, GhostsAreTintedTranslucentAndCachedUntilAnEdit) {
  POSEMLS_REQUIRE_OPENGL();
  ASSERT_EQ(document().currentFrame(), 20.0);
  const QImage plain = viewport().grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  ASSERT_FALSE(plain.isNull());
  action("onionStep5Action")->trigger();
  action("onionSkinAction")->trigger();
  const QImage onion = viewport().grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  const Tinted tinted = tintedPixels(plain, onion);
  EXPECT_GT(tinted.blue, 200) << "ghosts before the current frame are blue";
  EXPECT_GT(tinted.green, 200) << "ghosts after it are green";
  EXPECT_GT(tinted.blueShare, 0.05);
  EXPECT_LT(tinted.blueShare, 0.6) << "translucent: what is behind shows through";
  EXPECT_EQ(viewport().onionSkinCache().posedCount(), 4) << "frames 10, 15, 25 and 30";

  viewport().grabFramebuffer();
  EXPECT_EQ(viewport().onionSkinCache().posedCount(), 4) << "drawn again from the cache";
  document().setCurrentFrame(25.0);
  viewport().grabFramebuffer();
  EXPECT_EQ(viewport().onionSkinCache().posedCount(), 6) << "only frames 20 and 35 are new";
  EXPECT_EQ(viewport().onionSkinCache().size(), 4u) << "the cache keeps only what is shown";

  // An edit of the clip empties the cache: every ghost is posed again.
  Clip clip = document().clip();
  ASSERT_FALSE(clip.tracks.empty());
  clip.loop = !clip.loop;
  document().replaceClip(clip, "Loop playback");
  viewport().grabFramebuffer();
  EXPECT_EQ(viewport().onionSkinCache().posedCount(), 10);

  // Off draws no ghost.
  action("onionSkinAction")->trigger();
  document().setCurrentFrame(20.0);
  const QImage off = viewport().grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  const Tinted none = tintedPixels(plain, off);
  EXPECT_LT(none.blue + none.green, 20);
}

TEST_F(OnionSkin, ABodyThatBarelyMovesShowsNoGhostOverIt) {
  // Issue 34: a horse at a frame where it barely moves was blue and green blotches all
  // over (ghost and body fighting for each pixel). Only the waving arm moves here: the
  // ghosts show around it, not over the still body.
  POSEMLS_REQUIRE_OPENGL();
  Clip clip = document().clip();
  ASSERT_GT(clip.tracks.size(), 1u);
  std::string moving;
  for (const auto& [name, track] : clip.tracks)
    if (name.find("forearm") != std::string::npos && !track.rotation.empty()) moving = name;
  ASSERT_FALSE(moving.empty());
  for (auto it = clip.tracks.begin(); it != clip.tracks.end();)
    it = it->first == moving ? std::next(it) : clip.tracks.erase(it);
  document().replaceClip(clip, "only the forearm moves");
  const QImage plain = viewport().grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  const QRgb background = plain.pixel(2, 2);
  int body = 0;
  for (int y = 0; y < plain.height(); ++y)
    for (int x = 0; x < plain.width(); ++x) body += test::colorDistance(plain.pixel(x, y), background) > 12;
  ASSERT_GT(body, 2000);
  useADockThenTheView();
  action("onionStep1Action")->trigger();
  action("onionSkinAction")->trigger();
  const Tinted tinted = tintedPixels(plain, viewport().grabFramebuffer().convertToFormat(QImage::Format_RGB32));
  std::printf("[ ghosts   ] %d blue, %d green of %d body pixels\n", tinted.blue, tinted.green, body);
  EXPECT_GT(tinted.blue + tinted.green, 200) << "the forearm's ghosts show";
  EXPECT_LT(tinted.blue + tinted.green, body / 50) << "no ghost over the still body: " << tinted.blue << " blue, "
                                                   << tinted.green << " green of " << body << " body pixels";
}

TEST_F(OnionSkin, GhostsComeFromTheDisplayProxyWhereOneIsBuiltAndLieOnTheFullResult) {
  POSEMLS_REQUIRE_OPENGL();
  action("onionSkinAction")->trigger();
  viewport().grabFramebuffer();
  EXPECT_EQ(viewport().onionSkinCache().source().triangles.size(), document().restMesh().triangles.size());
  document().display().setProxySetting(4000);  // the figure is below the automatic threshold
  ASSERT_TRUE(QTest::qWaitFor([&] { return document().display().displayProxy().ready(); }, 60000)) << "no proxy built";
  viewport().grabFramebuffer();
  const DecimatedMesh& proxy = document().display().displayProxy().mesh();
  EXPECT_EQ(viewport().onionSkinCache().source().triangles.size(), proxy.mesh.triangles.size()) << "ghosts from the proxy";
  EXPECT_GT(viewport().onionSkinCache().posedCount(), 0);
  // A ghost's vertices are the full mesh's, posed the same way (IK included).
  const Pose pose = evaluatePose(document().clip(), document().rig(), 15.0);
  const auto full = document().display().posedPositions(document().rig(), pose, false),
             ghost = document().display().posedPositions(document().rig(), pose, true);
  ASSERT_EQ(ghost.size(), proxy.sourceVertex.size());
  float worst = 0.0f;
  for (std::size_t i = 0; i < ghost.size(); ++i) worst = std::max(worst, (ghost[i] - full[proxy.sourceVertex[i]]).norm());
  EXPECT_LT(worst, 1e-5f);
  EXPECT_GT((full[proxy.sourceVertex[0]] - document().restMesh().positions[proxy.sourceVertex[0]]).norm() +
                (full[proxy.sourceVertex.back()] - document().restMesh().positions[proxy.sourceVertex.back()]).norm(),
            0.0f)
      << "the frame is posed";
}

TEST(OnionSkinFrames, AreStepApartOnEachSideInsideTheClip) {
  EXPECT_EQ(OnionSkinCache::ghostFrames(20, 2, 5, 0, 60), (std::vector<double>{15, 10, 25, 30}));
  EXPECT_EQ(OnionSkinCache::ghostFrames(2, 3, 1, 0, 4), (std::vector<double>{1, 0, 3, 4}));
  EXPECT_TRUE(OnionSkinCache::ghostFrames(0, 2, 1, 0, 0).empty());
}

}  // namespace
}  // namespace posemls::ui
