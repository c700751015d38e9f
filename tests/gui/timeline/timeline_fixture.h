#pragma once
// The timeline tests' shared clip and rig, the document that holds them (every edit goes
// through it, as in the window), and the Timeline fixture: a shown timeline widget editing
// that clip, with helpers to click and drag on it.

#include <gtest/gtest.h>

#include <QApplication>
#include <QMouseEvent>
#include <QTest>
#include <QUndoStack>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "document/document.h"
#include "document/scene_loading.h"
#include "posemls/animation/animation.h"
#include "posemls/rig/rig.h"
#include "test_meshes.h"
#include "timeline/clip_editor.h"
#include "timeline/timeline_widget.h"

namespace posemls::test {

/// "arm" keyed on all three channels at 0, 10, 20; "leg" keyed on translation at 5, 15.
inline Clip testClip() {
  Clip clip;
  clip.name = "wave";
  clip.endFrame = 30;
  for (double f : {0.0, 10.0, 20.0}) {
    const float v = static_cast<float>(f);
    insertKey(clip, "arm", TranslationKey{f, Eigen::Vector3f(v, 1, 2)});
    insertKey(clip, "arm", RotationKey{f, Eigen::Quaternionf(Eigen::AngleAxisf(0.05f * v, Eigen::Vector3f::UnitZ()))});
    insertKey(clip, "arm", ScaleKey{f, Eigen::Vector2f(1 + 0.1f * v, 1)});
  }
  for (double f : {5.0, 15.0}) insertKey(clip, "leg", TranslationKey{f, Eigen::Vector3f(0, static_cast<float>(f), 0)});
  return clip;
}

/// A rig of two points, "arm" and "leg".
inline Rig testRig() {
  Rig rig;
  rig.name = "test";
  RigHandle arm;
  arm.name = "arm";
  RigHandle leg = arm;
  leg.name = "leg";
  leg.head = leg.tail = Eigen::Vector3f(1, 0, 0);
  rig.handles = {arm, leg};
  return rig;
}

/// The frames of the keys of `handle` on `channel`, in order.
inline std::vector<double> framesOf(const Clip& clip, const std::string& handle, Channel channel) {
  std::vector<double> out;
  for (const KeyId& key : allKeys(clip))
    if (key.handle == handle && key.channel == channel) out.push_back(key.frame);
  return out;
}

/// A document on a tetrahedron with testRig() and testClip(), edited through its
/// DocumentClipEditor as the window's timeline edits it. `previews` records, after every
/// pose change, the clip the pose was shown from: the preview clip, or nullopt for the clip.
struct ClipDocument {
  ui::Document document;
  ui::DocumentClipEditor editor{document};
  std::vector<std::optional<Clip>> previews;

  ClipDocument() {
    ui::LoadedScene scene;
    scene.mesh = tetrahedron();
    scene.project = ui::emptyProject();
    scene.project->rig = testRig();
    scene.project->clips = {testClip()};
    scene.displayName = "test";
    document.installScene(std::move(scene));
    QObject::connect(&document, &ui::Document::poseChanged, [this] {
      const Clip* preview = document.clipPreview();
      previews.push_back(preview ? std::optional<Clip>(*preview) : std::nullopt);
    });
  }
  const Clip& clip() const { return document.clip(); }
  QUndoStack& stack() { return *document.undoStack(); }
};

/// The timeline on the document's clip.
class Timeline : public testing::Test {
 protected:
  void SetUp() override {
    widget_.setClip(&doc_.clip());
    widget_.setClipEditor(&doc_.editor);
    QObject::connect(&doc_.document, &ui::Document::clipChanged, &widget_, [this] { widget_.refresh(); });
    widget_.resize(800, 160);
    widget_.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&widget_));
    widget_.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&widget_));
    ASSERT_EQ(widget_.rowCount(), 3);  // summary, arm, leg
  }

  QPoint marker(const char* handle, double frame) {
    const auto at = widget_.markerPosition(handle, frame);
    EXPECT_TRUE(at.has_value()) << "no marker of '" << handle << "' at " << frame;
    return at.value_or(QPoint());
  }
  QPoint ruler(double frame) const { return QPoint(qRound(widget_.xForFrame(frame)), widget_.rulerRect().center().y()); }
  QPoint at(double frame, int y) const { return QPoint(qRound(widget_.xForFrame(frame)), y); }

  /// A mouse move with the left button held and `modifiers` (QTest::mouseMove has none).
  void moveTo(QPoint pos, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QMouseEvent event(QEvent::MouseMove, QPointF(pos), widget_.mapToGlobal(QPointF(pos)), Qt::NoButton, Qt::LeftButton,
                      modifiers);
    QApplication::sendEvent(&widget_, &event);
  }
  void drag(QPoint from, QPoint to, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QTest::mousePress(&widget_, Qt::LeftButton, modifiers, from);
    for (int i = 1; i <= 4; ++i) moveTo(from + (to - from) * i / 4, modifiers);
    QTest::mouseRelease(&widget_, Qt::LeftButton, modifiers, to);
  }
  void click(QPoint pos, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QTest::mouseClick(&widget_, Qt::LeftButton, modifiers, pos);
  }

  /// Undo then redo of the one step on the stack restore `original_` then `after`.
  void expectUndoRedo(const Clip& after) {
    ASSERT_EQ(stack().count(), 1);
    stack().undo();
    EXPECT_TRUE(clipsEqual(clip(), original_)) << "undo restores the clip";
    stack().redo();
    EXPECT_TRUE(clipsEqual(clip(), after)) << "redo restores the edit";
  }

  const Clip& clip() const { return doc_.clip(); }
  QUndoStack& stack() { return doc_.stack(); }

  std::size_t selectedCount(const std::string& handle, double frame) const {
    return static_cast<std::size_t>(
        std::count_if(widget_.selectedKeys().begin(), widget_.selectedKeys().end(),
                      [&](const KeyId& key) { return key.handle == handle && std::abs(key.frame - frame) < 1e-9; }));
  }

  ClipDocument doc_;
  const Clip original_ = testClip();
  ui::TimelineWidget widget_;
};

}  // namespace posemls::test
