// The orbit camera's maths, without a window: properties, not magic numbers.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "viewport/camera.h"

namespace posemls::ui {
namespace {

// Normalized device coordinates of `p` (x, y in [-1, 1] when on screen) and its clip w.
Eigen::Vector4f clip(const OrbitCamera& camera, float aspect, const Eigen::Vector3f& p) {
  return camera.projectionMatrix(aspect) * camera.viewMatrix() * p.homogeneous();
}

Eigen::Vector2f ndc(const OrbitCamera& camera, float aspect, const Eigen::Vector3f& p) {
  const Eigen::Vector4f c = clip(camera, aspect, p);
  return c.head<2>() / c.w();
}

BoundingBox figureLikeBox() {
  BoundingBox box;
  box.min = {-0.8f, 0.0f, -0.2f};
  box.max = {0.8f, 1.8f, 0.25f};
  return box;
}

TEST(Camera, OrbitKeepsTheDistanceToTheTarget) {
  OrbitCamera camera;
  camera.setTarget({0.3f, 0.9f, -0.1f});
  camera.setDistance(4.0f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> angle(-2.0f, 2.0f);
  for (int i = 0; i < 100; ++i) {
    camera.orbit(angle(rng), angle(rng));
    EXPECT_NEAR((camera.eye() - camera.target()).norm(), 4.0f, 1e-4f);
    EXPECT_NEAR(camera.distance(), 4.0f, 1e-6f);
    EXPECT_LT(std::abs(camera.pitch()), 89.5f * std::numbers::pi_v<float> / 180.0f) << "pitch is clamped";
  }
}

TEST(Camera, FrameIsOrthonormalAndTheViewMatrixRigid) {
  OrbitCamera camera;
  camera.setAngles(0.7f, -0.4f);
  camera.setTarget({1, 2, 3});
  const Eigen::Vector3f r = camera.right(), u = camera.up(), f = camera.forward();
  EXPECT_NEAR(r.norm(), 1.0f, 1e-5f);
  EXPECT_NEAR(u.norm(), 1.0f, 1e-5f);
  EXPECT_NEAR(f.norm(), 1.0f, 1e-5f);
  EXPECT_NEAR(r.dot(u), 0.0f, 1e-5f);
  EXPECT_NEAR(r.dot(f), 0.0f, 1e-5f);
  EXPECT_TRUE(r.cross(u).isApprox(-f, 1e-5f));
  EXPECT_GT(u.y(), 0.0f) << "up stays on the world-up side";
  const Eigen::Matrix4f view = camera.viewMatrix();
  EXPECT_TRUE((view.block<3, 3>(0, 0) * view.block<3, 3>(0, 0).transpose()).isIdentity(1e-5f));
  EXPECT_TRUE((view * camera.eye().homogeneous()).head<3>().isZero(1e-4f)) << "the eye maps to the origin";
  const Eigen::Vector4f target = view * camera.target().homogeneous();
  EXPECT_NEAR(target.z(), -camera.distance(), 1e-4f) << "the target is straight ahead";
  EXPECT_TRUE(target.head<2>().isZero(1e-4f));
}

TEST(Camera, FrameAllContainsTheBoxForEveryViewAndAspect) {
  const BoundingBox box = figureLikeBox();
  for (const ViewPreset view : {ViewPreset::Front, ViewPreset::Side, ViewPreset::ThreeQuarter}) {
    for (const float aspect : {0.5f, 1.0f, 4.0f / 3.0f, 16.0f / 9.0f, 3.0f}) {
      OrbitCamera camera;
      camera.setView(view);
      camera.setDistance(100.0f);  // far off first: frame must come back
      camera.frame(box, aspect);
      float extent = 0.0f;
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3f corner((i & 1) ? box.max.x() : box.min.x(), (i & 2) ? box.max.y() : box.min.y(),
                                     (i & 4) ? box.max.z() : box.min.z());
        const Eigen::Vector4f c = clip(camera, aspect, corner);
        ASSERT_GT(c.w(), camera.nearPlane()) << "corner " << i << " is in front of the near plane";
        const Eigen::Vector3f p = c.head<3>() / c.w();
        EXPECT_LE(p.cwiseAbs().head<2>().maxCoeff(), 1.0f) << "corner " << i << " on screen, aspect " << aspect;
        EXPECT_LT(p.z(), 1.0f) << "corner " << i << " before the far plane";
        extent = std::max(extent, p.cwiseAbs().head<2>().maxCoeff());
      }
      EXPECT_GT(extent, 0.75f) << "the box fills the view, not a corner of it (aspect " << aspect << ")";
      EXPECT_TRUE(camera.target().isApprox(box.center()));
    }
  }
}

TEST(Camera, FrameOfAnEmptyBoxChangesNothing) {
  OrbitCamera camera;
  camera.setDistance(5.0f);
  camera.frame(BoundingBox{}, 1.0f);
  EXPECT_FLOAT_EQ(camera.distance(), 5.0f);
  EXPECT_TRUE(camera.target().isZero());
}

TEST(Camera, ZoomAtTheCentreMovesStraightAtTheTarget) {
  OrbitCamera camera;
  camera.setAngles(0.5f, 0.2f);
  camera.setTarget({0, 1, 0});
  camera.setDistance(4.0f);
  camera.zoom(0.5f, Eigen::Vector2f::Zero(), 1.5f);
  EXPECT_NEAR(camera.distance(), 2.0f, 1e-5f);
  EXPECT_TRUE(camera.target().isApprox(Eigen::Vector3f(0, 1, 0)));
}

TEST(Camera, ZoomTowardsTheCursorKeepsThePointUnderItStill) {
  OrbitCamera camera;
  camera.setAngles(-0.3f, 0.25f);
  camera.setTarget({0, 0.9f, 0});
  camera.setDistance(4.0f);
  const float aspect = 1.6f;
  const Eigen::Vector2f cursor(0.6f, -0.35f);
  // The point under the cursor on the target's depth plane.
  const float halfHeight = camera.distance() * std::tan(0.5f * camera.fovY());
  const Eigen::Vector3f anchor =
      camera.target() + camera.right() * cursor.x() * halfHeight * aspect + camera.up() * cursor.y() * halfHeight;
  ASSERT_TRUE(ndc(camera, aspect, anchor).isApprox(cursor, 1e-4f));
  camera.zoom(0.7f, cursor, aspect);
  EXPECT_NEAR(camera.distance(), 2.8f, 1e-5f);
  EXPECT_TRUE(ndc(camera, aspect, anchor).isApprox(cursor, 1e-4f)) << "the point under the cursor stays under it";
  camera.zoom(1.0f / 0.7f, cursor, aspect);
  EXPECT_TRUE(camera.target().isApprox(Eigen::Vector3f(0, 0.9f, 0), 1e-4f)) << "zooming back out undoes it";
}

TEST(Camera, ZoomIgnoresNonPositiveFactors) {
  OrbitCamera camera;
  camera.setDistance(3.0f);
  camera.zoom(0.0f, Eigen::Vector2f::Zero(), 1.0f);
  camera.zoom(-2.0f, Eigen::Vector2f::Zero(), 1.0f);
  camera.zoom(std::nanf(""), Eigen::Vector2f::Zero(), 1.0f);
  EXPECT_FLOAT_EQ(camera.distance(), 3.0f);
}

TEST(Camera, PanMovesTheTargetPointWithTheCursor) {
  OrbitCamera camera;
  camera.setAngles(0.4f, 0.3f);
  camera.setTarget({0, 1, 0});
  camera.setDistance(3.0f);
  const float height = 600.0f, aspect = 1.5f;
  const Eigen::Vector3f point = camera.target();  // on screen at the centre
  camera.pan(60.0f, -30.0f, height);
  EXPECT_FLOAT_EQ(camera.distance(), 3.0f);
  // 60 px right and 30 px up of a 600 px tall view: ndc (60 / 450, 30 / 300).
  EXPECT_TRUE(ndc(camera, aspect, point).isApprox(Eigen::Vector2f(60.0f / (0.5f * height * aspect), 30.0f / 300.0f), 1e-4f));
}

TEST(Camera, ViewPresetsHaveTheirNamesAndDirections) {
  EXPECT_EQ(viewPresetFromName("front"), ViewPreset::Front);
  EXPECT_EQ(viewPresetFromName("side"), ViewPreset::Side);
  EXPECT_EQ(viewPresetFromName("three-quarter"), ViewPreset::ThreeQuarter);
  EXPECT_EQ(viewPresetFromName("top"), std::nullopt);
  EXPECT_EQ(viewPresetFromName(""), std::nullopt);

  OrbitCamera camera;
  camera.setView(ViewPreset::Front);
  EXPECT_TRUE(camera.forward().isApprox(-Eigen::Vector3f::UnitZ(), 1e-5f)) << "front looks at the +Z face";
  camera.setView(ViewPreset::Side);
  EXPECT_TRUE(camera.forward().isApprox(-Eigen::Vector3f::UnitX(), 1e-5f)) << "side looks at the +X side";
  camera.setView(ViewPreset::ThreeQuarter);
  EXPECT_LT(camera.forward().z(), -0.5f);
  EXPECT_LT(camera.forward().x(), -0.2f);
  EXPECT_LT(camera.forward().y(), 0.0f) << "three-quarter looks down a little";
}

TEST(Camera, ClipPlanesHoldTheGround) {
  OrbitCamera camera;
  camera.frame(figureLikeBox(), 1.0f);
  EXPECT_GT(camera.nearPlane(), 0.0f);
  EXPECT_GE(camera.farPlane(), camera.distance() + OrbitCamera::kGroundExtent * camera.sceneRadius());
}

}  // namespace
}  // namespace posemls::ui
