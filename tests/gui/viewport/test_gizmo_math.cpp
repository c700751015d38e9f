// The pure maths under the viewport's tools: rays through pixels, picking handles and
// joints, gizmo hit tests, drag deltas and how world moves become local transforms.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gui_test_support.h"
#include "tools/limb_probe.h"
#include "tools/transform_math.h"
#include "tools/transform_session.h"
#include "viewport/gizmo.h"
#include "viewport/handle_geometry.h"
#include "viewport/overlay_scene.h"
#include "viewport/picking.h"
#include "viewport/view_ray.h"

namespace posemls::ui {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
const Eigen::Vector2f kView(800.0f, 600.0f);

OrbitCamera frontCamera() {
  OrbitCamera camera;
  camera.setView(ViewPreset::Front);
  camera.setTarget(Eigen::Vector3f(0, 1, 0));
  camera.setDistance(4.0f);
  return camera;
}

// An arm: a root bone along +X and its child further along.
Rig arm() {
  Rig rig;
  rig.name = "arm";
  RigHandle upper;
  upper.name = "upper";
  upper.type = HandleType::Ellipsoid;
  upper.head = {0, 1, 0};
  upper.tail = {1, 1, 0};
  upper.radius = 0.1f;
  RigHandle lower = upper;
  lower.name = "lower";
  lower.head = {1, 1, 0};
  lower.tail = {2, 1, 0};
  lower.parent = 0;
  rig.handles = {upper, lower};
  return rig;
}

TEST(Gizmo, RayThroughAProjectedPointHitsIt) {
  const OrbitCamera camera = frontCamera();
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0.7f, 1.4f, -0.3f), Eigen::Vector3f(-1, 0, 1)}) {
    const auto pixel = projectToPixel(camera, p, kView);
    ASSERT_TRUE(pixel);
    const Ray ray = viewRay(camera, *pixel, kView);
    EXPECT_NEAR(ray.direction.norm(), 1.0f, 1e-5f);
    const Eigen::Vector3f off = (p - ray.origin) - (p - ray.origin).dot(ray.direction) * ray.direction;
    EXPECT_LT(off.norm(), 1e-4f) << p.transpose();
  }
  EXPECT_TRUE(projectToPixel(camera, Eigen::Vector3f(0, 1, 0), kView)->isApprox(0.5f * kView, 1e-4f)) << "the target is central";
  EXPECT_FALSE(projectToPixel(camera, camera.eye() - camera.forward(), kView)) << "behind the eye";
}

TEST(Gizmo, RaysMeetEllipsoidsAndSpheresWhereTheyAreDrawn) {
  const Rig rig = arm();
  const Eigen::Affine3f shape = handleShapeMatrix(rig.handles[0], Eigen::Affine3f::Identity());
  // The drawn ellipsoid: semi-major sqrt(0.5^2 + 0.1^2) along X round (0.5, 1, 0), radius 0.1 across.
  EXPECT_TRUE((shape * Eigen::Vector3f(1, 0, 0)).isApprox(Eigen::Vector3f(0.5f + rig.handles[0].semiMajor(), 1, 0), 1e-5f));
  EXPECT_NEAR((shape * Eigen::Vector3f(0, 0, 1) - Eigen::Vector3f(0.5f, 1, 0)).norm(), 0.1f, 1e-5f);
  const Ray down{{0.5f, 3, 0}, {0, -1, 0}};
  const auto t = intersectShape(down, shape);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 1.9f, 1e-4f) << "enters the top at y = 1.1";
  EXPECT_FALSE(intersectShape(Ray{{0.5f, 3, 0.2f}, {0, -1, 0}}, shape)) << "passes beside it";
  EXPECT_FALSE(intersectShape(Ray{{0.5f, 3, 0}, {0, 1, 0}}, shape)) << "points away";
}

TEST(Gizmo, PickingFindsTheHandleUnderTheCursorAndFollowsThePose) {
  const Rig rig = arm();
  const OrbitCamera camera = frontCamera();
  std::vector<Eigen::Affine3f> globals(2, Eigen::Affine3f::Identity());
  const auto at = [&](const Eigen::Vector3f& p) { return viewRay(camera, *projectToPixel(camera, p, kView), kView); };
  EXPECT_EQ(pickHandle(rig, globals, at({0.4f, 1, 0}))->handle, 0);
  EXPECT_EQ(pickHandle(rig, globals, at({1.6f, 1, 0}))->handle, 1);
  EXPECT_FALSE(pickHandle(rig, globals, at({0.5f, 1.6f, 0})));
  // Posed: the whole arm turned up 90 degrees about the shoulder (the origin's y = 1 line).
  Pose pose = Pose::rest(2);
  pose.locals[0].rotation = Eigen::AngleAxisf(kPi / 2, Eigen::Vector3f::UnitZ());
  globals = globalTransforms(rig, pose);
  EXPECT_EQ(pickHandle(rig, globals, at({0, 2.6f, 0}))->handle, 1) << "the lower arm is now above";
  EXPECT_FALSE(pickHandle(rig, globals, at({1.6f, 1, 0})));
  const auto joint = pickJoint(rig, globals, camera, *projectToPixel(camera, {0, 3, 0}, kView), kView, 6.0f);
  ASSERT_TRUE(joint);
  EXPECT_EQ(*joint, (JointRef{1, true}));
}

TEST(Gizmo, ConnectedJointsMoveTogether) {
  const Rig rig = arm();
  const auto joints = connectedJoints(rig, JointRef{0, true}, 2.0f);
  ASSERT_EQ(joints.size(), 2u);
  EXPECT_EQ(joints[1], (JointRef{1, false})) << "the child's head is glued to the tail";
  EXPECT_EQ(connectedJoints(rig, JointRef{0, false}, 2.0f).size(), 1u);
}

TEST(Gizmo, HitTestsFindEachPartWhereItIsDrawn) {
  const OrbitCamera camera = frontCamera();
  const GizmoFrame frame = makeGizmoFrame({0, 1, 0}, Eigen::Matrix3f::Identity(), camera, kView.y());
  const Eigen::Vector2f centre = *projectToPixel(camera, frame.pivot, kView);
  EXPECT_NEAR((*projectToPixel(camera, frame.pivot + frame.size * Eigen::Vector3f::UnitX(), kView) - centre).norm(), kGizmoPixels,
              0.5f);
  const auto pixel = [&](const Eigen::Vector3f& offset) {
    return *projectToPixel(camera, frame.pivot + frame.size * offset, kView);
  };
  EXPECT_EQ(hitGizmo(GizmoKind::Translate, frame, camera, pixel({0.7f, 0, 0}), kView), GizmoPart::AxisX);
  EXPECT_EQ(hitGizmo(GizmoKind::Translate, frame, camera, pixel({0, 0.7f, 0}), kView), GizmoPart::AxisY);
  EXPECT_EQ(hitGizmo(GizmoKind::Translate, frame, camera, pixel({0.4f, 0.4f, 0}), kView), GizmoPart::PlaneZ);
  EXPECT_EQ(hitGizmo(GizmoKind::Translate, frame, camera, pixel({-0.7f, -0.7f, 0}), kView), GizmoPart::None);
  // Seen from the front, ring Z is a circle, rings X and Y edge-on lines through the centre.
  const float c = std::cos(kPi / 4), s = std::sin(kPi / 4);
  EXPECT_EQ(hitGizmo(GizmoKind::Rotate, frame, camera, pixel({c, s, 0}), kView), GizmoPart::RingZ);
  EXPECT_EQ(hitGizmo(GizmoKind::Rotate, frame, camera, pixel({0, 0.6f, 0}), kView), GizmoPart::RingX);
  EXPECT_EQ(hitGizmo(GizmoKind::Rotate, frame, camera, pixel({1.2f * c, 1.2f * s, 0}), kView), GizmoPart::RingView);
  // Scale: along the bone is Y (as in Blender), across X and Z.
  EXPECT_EQ(hitGizmo(GizmoKind::Scale, frame, camera, pixel({0.6f, 0, 0}), kView), GizmoPart::ScaleRadial);
  EXPECT_EQ(hitGizmo(GizmoKind::Scale, frame, camera, pixel({0, 0.6f, 0}), kView), GizmoPart::ScaleAxial);
}

TEST(Gizmo, DragDeltasFollowTheCursorAlongAxesAndPlanes) {
  const OrbitCamera camera = frontCamera();
  const Eigen::Vector3f pivot(0, 1, 0);
  const auto ray = [&](const Eigen::Vector3f& p) { return viewRay(camera, *projectToPixel(camera, p, kView), kView); };
  const Eigen::Vector3f along =
      axisDragDelta(ray(pivot), ray(pivot + Eigen::Vector3f(0.3f, 0.2f, 0)), pivot, Eigen::Vector3f::UnitX());
  EXPECT_LT((along - Eigen::Vector3f(0.3f, 0, 0)).norm(), 0.005f)
      << "about the cursor's move along X (perspective bends it)" << along.transpose();
  const Eigen::Vector3f inPlane =
      planeDragDelta(ray(pivot), ray(pivot + Eigen::Vector3f(0.3f, 0.2f, 0)), pivot, Eigen::Vector3f::UnitZ());
  EXPECT_TRUE(inPlane.isApprox(Eigen::Vector3f(0.3f, 0.2f, 0), 1e-4f)) << inPlane.transpose();
  EXPECT_TRUE(axisDragDelta(ray(pivot), ray(pivot + Eigen::Vector3f(0, 0.2f, 0)), pivot, Eigen::Vector3f::UnitZ()).isZero())
      << "an axis pointing at the eye does not move";
  EXPECT_NEAR(screenAngle({0, 0}, {10, 0}, {0, -10}), kPi / 2, 1e-5f) << "up on screen is counter-clockwise";
  EXPECT_NEAR(worldAngle(0.3f, Eigen::Vector3f::UnitZ(), camera.forward()), 0.3f, 1e-6f);
  EXPECT_NEAR(worldAngle(0.3f, -Eigen::Vector3f::UnitZ(), camera.forward()), -0.3f, 1e-6f);
  EXPECT_NEAR(screenScale({0, 0}, {10, 0}, {0, 25}), 2.5f, 1e-5f);
}

TEST(Gizmo, WorldMovesBecomeLocalTransformsThatReproduceThem) {
  const Rig rig = arm();
  Pose pose = Pose::rest(2);
  pose.locals[0].rotation = Eigen::AngleAxisf(0.7f, Eigen::Vector3f(0.2f, 0.3f, 1).normalized());
  pose.locals[1].rotation = Eigen::AngleAxisf(-0.4f, Eigen::Vector3f::UnitY());
  const auto globals = globalTransforms(rig, pose);
  // Translate the child by a world vector: its posed head moves by exactly that.
  const Eigen::Vector3f d(0.1f, -0.2f, 0.3f);
  Pose moved = pose;
  moved.locals[1] = translatedInWorld(rig, globals, 1, pose.locals[1], d);
  const Eigen::Vector3f before = globals[1] * rig.handles[1].head;
  EXPECT_TRUE((globalTransforms(rig, moved)[1] * rig.handles[1].head).isApprox(before + d, 1e-5f));
  // Rotate it about a world axis round its pivot: its global rotation turns by exactly that.
  const Eigen::Vector3f axis = Eigen::Vector3f(1, 1, 0).normalized();
  Pose turned = pose;
  turned.locals[1] = rotatedInWorld(rig, globals, 1, pose.locals[1], axis, 0.5f);
  const auto after = globalTransforms(rig, turned);
  EXPECT_TRUE((after[1] * rig.handles[1].head).isApprox(before, 1e-5f)) << "the pivot stays";
  const Eigen::Matrix3f expected = Eigen::AngleAxisf(0.5f, axis).toRotationMatrix() * globals[1].linear();
  EXPECT_TRUE(after[1].linear().isApprox(expected, 1e-5f));
  EXPECT_EQ(topmostHandles(rig, {1, 0}), std::vector<int>{0}) << "the child follows its selected parent";
  // Local axes: Y along the posed bone (as in Blender), right-handed.
  const Eigen::Matrix3f local = transformAxes(rig, globals, 1, TransformSpace::Local);
  const Eigen::Vector3f bone = (globals[1] * rig.handles[1].tail - globals[1] * rig.handles[1].head).normalized();
  EXPECT_TRUE(Eigen::Vector3f(local.col(kBoneAxis)).isApprox(bone, 1e-5f));
  EXPECT_TRUE((local.transpose() * local).isIdentity(1e-5f));
  EXPECT_NEAR(local.determinant(), 1.0f, 1e-5f);
}

TEST(Gizmo, ASessionRotatesAboutItsConstraintAndTakesTypedDegrees) {
  const Rig rig = arm();
  const OrbitCamera camera = frontCamera();
  const Pose rest = Pose::rest(2);
  const Eigen::Vector3f pivot = rig.handles[1].head;
  const Eigen::Vector2f centre = *projectToPixel(camera, pivot, kView);
  TransformSession session(GizmoKind::Rotate, rig, rest, {1}, pivot, Eigen::Matrix3f::Identity(), camera, kView,
                           centre + Eigen::Vector2f(50, 0));
  session.toggleConstraint(Constraint::Axis, 2);
  // A quarter turn counter-clockwise on screen, in steps: about +Z, which faces the eye.
  Pose pose;
  for (int i = 1; i <= 9; ++i) {
    const float a = kPi / 2 * float(i) / 9.0f;
    pose = session.update(centre + 50.0f * Eigen::Vector2f(std::cos(a), -std::sin(a)));
  }
  EXPECT_TRUE(pose.locals[1].rotation.isApprox(Eigen::Quaternionf(Eigen::AngleAxisf(kPi / 2, Eigen::Vector3f::UnitZ())), 1e-4f));
  EXPECT_TRUE(pose.locals[0].isIdentity()) << "only the chosen handle turns";
  session.setTypedValue(30.0f);
  pose = session.update(centre);
  EXPECT_NEAR(Eigen::AngleAxisf(pose.locals[1].rotation).angle(), kPi / 6, 1e-5f);
  EXPECT_NE(session.describe().find("30.0"), std::string::npos) << session.describe();
  session.toggleConstraint(Constraint::Axis, 2);
  EXPECT_EQ(session.constraint(), Constraint::None) << "Z twice frees it";
}

TEST(Gizmo, AnAxisKeyCyclesParentThenLocalThenFree) {
  const Rig rig = arm();
  const OrbitCamera camera = frontCamera();
  const Eigen::Vector3f pivot = rig.handles[1].head;
  const Eigen::Vector2f centre = *projectToPixel(camera, pivot, kView);
  const Eigen::Matrix3f parent = Eigen::Matrix3f::Identity();
  const Eigen::Matrix3f local = Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()).toRotationMatrix();
  TransformSession session(GizmoKind::Rotate, rig, Pose::rest(2), {1}, pivot, parent, camera, kView,
                           centre + Eigen::Vector2f(50, 0));
  session.setTypedValue(30.0f);
  const auto turnAxis = [&] { return Eigen::AngleAxisf(session.update(centre).locals[1].rotation).axis(); };
  session.cycleConstraint(Constraint::Axis, 1, parent, local);
  EXPECT_TRUE(turnAxis().isApprox(Eigen::Vector3f::UnitY(), 1e-5f)) << "Y: the parent's Y";
  EXPECT_NE(session.describe().find("parent"), std::string::npos) << session.describe();
  session.cycleConstraint(Constraint::Axis, 1, parent, local);
  EXPECT_TRUE(turnAxis().isApprox(Eigen::Vector3f(local.col(1)), 1e-5f)) << "Y Y: the handle's own Y";
  EXPECT_NE(session.describe().find("local"), std::string::npos) << session.describe();
  session.cycleConstraint(Constraint::Axis, 1, parent, local);
  EXPECT_EQ(session.constraint(), Constraint::None) << "Y Y Y frees it";
  session.cycleConstraint(Constraint::Axis, 2, parent, local);
  EXPECT_EQ(session.axis(), 2);
  EXPECT_TRUE(turnAxis().isApprox(Eigen::Vector3f::UnitZ(), 1e-5f)) << "another key starts on the parent's axes again";
}

TEST(Gizmo, AJointGoesMidwayThroughTheLimbUnderTheRay) {
  // Two balls in a row along the ray: the joint goes into the first one.
  Mesh mesh = test::uvSphere(24, 32, 0.5f, Eigen::Vector3f(0, 0, 0));
  const Mesh second = test::uvSphere(24, 32, 0.5f, Eigen::Vector3f(0, 0, -2));
  const auto offset = std::uint32_t(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), second.positions.begin(), second.positions.end());
  for (Triangle t : second.triangles) mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const TriangleGrid grid(mesh);
  const auto crossing = firstCrossing(grid, Ray{{0.1f, 0.2f, 5.0f}, {0, 0, -1}});
  ASSERT_TRUE(crossing);
  EXPECT_NEAR(crossing->middle().z(), 0.0f, 0.01f) << "the middle of the first ball, not of both";
  EXPECT_NEAR(crossing->halfChord(), std::sqrt(0.25f - 0.05f), 0.01f);
  const auto inside = firstCrossing(grid, Ray{{0, 0, 0.2f}, {0, 0, -1}});
  ASSERT_TRUE(inside) << "a ray from inside leaves it";
  EXPECT_NEAR(inside->middle().z(), -0.15f, 0.01f);
  EXPECT_FALSE(firstCrossing(grid, Ray{{2, 0, 5}, {0, 0, -1}}));
  const auto surface = surfacePoint(grid, Ray{{0, 0, 5}, {0, 0, -1}});
  ASSERT_TRUE(surface);
  EXPECT_NEAR(surface->z(), 0.5f, 0.01f);
}

TEST(Gizmo, TheOverlayHighlightsTheSelection) {
  const Rig rig = arm();
  const std::vector<Eigen::Affine3f> globals(2, Eigen::Affine3f::Identity());
  OverlayScene plain, selected;
  addHandles(plain, rig, globals, {});
  HandleHighlight highlight;
  highlight.selection = {1};
  highlight.joints = true;
  addHandles(selected, rig, globals, highlight);
  ASSERT_EQ(plain.solids.size(), 2u);
  EXPECT_GT(selected.solids[1].color[3], plain.solids[1].color[3]) << "the selected handle is more opaque";
  EXPECT_EQ(selected.solids[0].color[3], plain.solids[0].color[3]);
  EXPECT_EQ(plain.points.size(), 0u);
  EXPECT_EQ(selected.points.size(), 4u) << "heads and tails while editing the rig";
  EXPECT_EQ(plain.lines.size(), 4u) << "two axes; the child's link coincides with its parent's tail";
}

}  // namespace
}  // namespace posemls::ui
