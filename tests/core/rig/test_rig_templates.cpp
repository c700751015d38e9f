// The shipped rig templates (rigs/*.json) against the meshes they were laid out for:
// every joint lies inside the closed surface and clear of it, the handle counts are the
// documented ones, and the bones form a connected skeleton. The generic templates
// (biped, quadruped) are fitted with fitRig() to the human, the armadillo, the bundled
// figure and a capsule animal: every fitted joint inside, the skeleton the right way up.
//
// Insideness is the generalised winding number (core's mesh_queries.h: the sum of the
// signed solid angles of all triangles, over 4 pi): about 1 inside a closed surface,
// about 0 outside, robust to small cracks. Clearance is the exact distance to the
// nearest triangle. Both are O(F) per point, which is fine for the few dozen joints of a rig.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "figure/marching_cubes.h"
#include "posemls/base/errors.h"
#include "posemls/figure/figure.h"
#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/rig/rig.h"
#include "posemls/rig/rig_io.h"
#include "posemls/rig/rig_ops.h"
#include "test_paths.h"

namespace posemls {
namespace {

using Vec = Eigen::Vector3d;

Vec toD(const Eigen::Vector3f& v) { return v.cast<double>(); }

/// Distance from (y0, y1), both >= 0 and outside, to the ellipse with semi-axes e0 >= e1
/// (Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid").
double distanceToEllipse(double e0, double e1, double y0, double y1) {
  if (y1 <= 0.0) return std::max(0.0, y0 - e0);
  if (y0 <= 0.0) return std::max(0.0, y1 - e1);
  const double z0 = y0 / e0, z1 = y1 / e1;
  const double g = z0 * z0 + z1 * z1 - 1.0;
  if (g <= 0.0) return 0.0;
  const double r0 = (e0 / e1) * (e0 / e1);
  const double n0 = r0 * z0;
  double s0 = z1 - 1.0, s1 = std::hypot(n0, z1) - 1.0, s = 0.0;
  for (int i = 0; i < 200; ++i) {
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    const double ratio0 = n0 / (s + r0), ratio1 = z1 / (s + 1.0);
    const double gs = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
    if (gs > 0.0) s0 = s;
    else if (gs < 0.0)
      s1 = s;
    else
      break;
  }
  const double x0 = r0 * y0 / (s + r0), x1 = y1 / (s + 1.0);
  return std::hypot(x0 - y0, x1 - y1);
}

/// Distance from p to the handle's drawn shape (0 inside it): the ellipsoid confocal with
/// head and tail whose minor semi-axis is the radius, or a point handle's sphere.
double distanceToDrawnShape(const Handle& h, const Vec& p) {
  const Vec head = toD(h.head), tail = toD(h.tail);
  const double r = h.radius;
  const double c = 0.5 * (tail - head).norm();
  if (c <= 0.0) return std::max(0.0, (p - head).norm() - r);
  const double l = std::sqrt(c * c + r * r);
  if ((p - head).norm() + (p - tail).norm() <= 2.0 * l) return 0.0;
  const Vec axis = (tail - head) / (2.0 * c);
  const Vec v = p - 0.5 * (head + tail);
  const double along = std::abs(v.dot(axis));
  const double across = std::sqrt(std::max(0.0, v.squaredNorm() - along * along));
  return distanceToEllipse(l, r, along, across);
}

/// A capsule's signed distance.
float capsule(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float r) {
  const Eigen::Vector3f ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
  return (p - a - t * ab).norm() - r;
}

/// A four-legged animal on all fours along +Z, Y-up, about 0.95 tall: the union of
/// capsules (body, neck, head, four legs with feet, tail) through core's marching cubes.
Mesh quadrupedMesh() {
  const PointField field = [](const Eigen::Vector3f& p) {
    float d = capsule(p, {0, 0.64f, -0.45f}, {0, 0.64f, 0.4f}, 0.16f);
    d = std::min(d, capsule(p, {0, 0.64f, 0.35f}, {0, 0.84f, 0.58f}, 0.08f));
    d = std::min(d, capsule(p, {0, 0.86f, 0.6f}, {0, 0.84f, 0.8f}, 0.09f));
    for (float x : {-0.13f, 0.13f})
      for (float z : {-0.35f, 0.35f}) {
        d = std::min(d, capsule(p, {x, 0.6f, z}, {x, 0.07f, z}, 0.06f));
        d = std::min(d, capsule(p, {x, 0.05f, z - 0.02f}, {x, 0.045f, z + 0.08f}, 0.045f));
      }
    return std::min(d, capsule(p, {0, 0.64f, -0.5f}, {0, 0.45f, -0.9f}, 0.035f));
  };
  const float h = 0.015f;
  return marchingCubes(sampleGrid(field, Eigen::Vector3f(-0.4f, -0.05f, -1.1f), h, Eigen::Vector3i(55, 75, 148)));
}

/// The meshes the templates are tested on: a file in ../shared/meshes, "figure" for the
/// bundled figure, "quadruped" for the capsule animal. Built once.
const Mesh& meshFor(const std::string& name) {
  static std::map<std::string, Mesh> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Mesh mesh = name == "figure" ? makeFigure() : name == "quadruped" ? quadrupedMesh() : loadMesh(test::sharedMesh(name));
  return cache.emplace(name, std::move(mesh)).first->second;
}

Rig templateRig(const std::string& file) { return loadRig(test::sourceDir() / "rigs" / file); }

struct Template {
  std::string rigFile;
  std::string meshFile;  ///< the mesh it was laid out for; empty for a generic template (fitted below)
  std::size_t ellipsoids;
  std::size_t points;
};

std::ostream& operator<<(std::ostream& os, const Template& t) { return os << t.rigFile; }

class RigTemplate : public ::testing::TestWithParam<Template> {
 protected:
  static Rig loadTemplateRig(const Template& t) { return templateRig(t.rigFile); }
};

TEST_P(RigTemplate, HasTheDocumentedHandleCounts) {
  const Template& t = GetParam();
  const Rig rig = loadTemplateRig(t);
  std::size_t ellipsoids = 0, points = 0, roots = 0;
  for (const RigHandle& h : rig.handles) {
    (h.type == HandleType::Ellipsoid ? ellipsoids : points) += 1;
    if (h.parent < 0) ++roots;
  }
  EXPECT_EQ(ellipsoids, t.ellipsoids);
  EXPECT_EQ(points, t.points);
  EXPECT_EQ(roots, 1u) << "one root bone";
  // Left and right come in pairs, .L on the positive side of the symmetry plane.
  for (int i = 0; i < int(rig.handles.size()); ++i) {
    const RigHandle& h = rig.handles[i];
    if (sideOfName(h.name) == HandleSide::Centre) continue;
    EXPECT_GE(mirrorOf(rig, i), 0) << h.name << " has no mirror";
    EXPECT_EQ(rig.symmetry.signedDistance(h.head) > 0.0f, sideOfName(h.name) == HandleSide::Left) << h.name;
  }
}

TEST_P(RigTemplate, JointsLieInsideTheSurfaceAndClearOfIt) {
  const Template& t = GetParam();
  if (t.meshFile.empty()) GTEST_SKIP() << t.rigFile << " is generic: FitTemplate below fits it to meshes";
  const Rig rig = loadTemplateRig(t);
  const Mesh& mesh = meshFor(t.meshFile);
  ASSERT_GT(mesh.faceCount(), 0u);
  for (const RigHandle& h : rig.handles) {
    std::vector<std::pair<const char*, Vec>> joints;
    if (h.type == HandleType::Ellipsoid) {
      joints = {{"head", toD(h.head)}, {"tail", toD(h.tail)}};
    } else {
      joints = {{"position", toD(h.head)}};
    }
    for (const auto& [which, p] : joints) {
      const double w = windingNumber(mesh, p);
      EXPECT_GT(w, 0.5) << h.name << " " << which << " (" << p.transpose() << ") is outside " << t.meshFile << ": winding number "
                        << w;
      const double d = distanceToMesh(mesh, p);
      EXPECT_GE(d, 0.5 * h.radius) << h.name << " " << which << " (" << p.transpose() << ") is " << d
                                   << " from the surface, less than half its radius " << h.radius;
    }
  }
}

TEST_P(RigTemplate, BonesFormAConnectedSkeleton) {
  // Every non-root bone's head (its pivot) sits at its parent's tail or within one
  // parent-radius of the parent's drawn ellipsoid (inside it counts as 0): a thigh may
  // hang from the bottom of the spine, an arm from its side, but nothing floats free.
  const Rig rig = loadTemplateRig(GetParam());
  for (const RigHandle& h : rig.handles) {
    if (h.parent < 0 || h.type != HandleType::Ellipsoid) continue;
    const RigHandle& parent = rig.handles[h.parent];
    const Vec head = toD(h.head);
    const double gap = std::min((head - toD(parent.tail)).norm(), distanceToDrawnShape(parent, head));
    EXPECT_LE(gap, parent.radius) << h.name << "'s head is " << gap << " from its parent " << parent.name;
  }
  // Point handles (feet, ...) hang close to their parent bone too: within twice its radius.
  for (const RigHandle& h : rig.handles) {
    if (h.parent < 0 || h.type != HandleType::Point) continue;
    const RigHandle& parent = rig.handles[h.parent];
    const double gap = distanceToDrawnShape(parent, toD(h.head));
    EXPECT_LE(gap, 2.0 * parent.radius) << h.name << " is " << gap << " from its parent " << parent.name;
  }
}

TEST(RigTemplateGeometry, DistanceToTheDrawnShape) {
  // Checks the helper the skeleton test relies on (mesh queries are tested in test_mesh_queries).
  RigHandle bone;
  bone.type = HandleType::Ellipsoid;
  bone.head = Eigen::Vector3f(-4.0f, 0.0f, 0.0f);
  bone.tail = Eigen::Vector3f(4.0f, 0.0f, 0.0f);
  bone.radius = 3.0f;  // semi-major 5
  EXPECT_EQ(distanceToDrawnShape(bone, Vec(0, 2.9, 0)), 0.0);
  EXPECT_NEAR(distanceToDrawnShape(bone, Vec(7, 0, 0)), 2.0, 1e-9);
  EXPECT_NEAR(distanceToDrawnShape(bone, Vec(0, 0, -4)), 1.0, 1e-9);
  EXPECT_NEAR(distanceToDrawnShape(bone, Vec(-5, 0.5, 0)), distanceToDrawnShape(bone, Vec(5, -0.5, 0)), 1e-12);
  EXPECT_GT(distanceToDrawnShape(bone, Vec(5, 0.5, 0)), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Shipped, RigTemplate,
                         ::testing::Values(Template{"armadillo.json", "armadillo.obj", 13, 2},
                                           Template{"human.json", "human_man.obj", 19, 0},
                                           Template{"figure.json", "figure", 22, 0}, Template{"biped.json", "", 19, 0},
                                           Template{"quadruped.json", "", 19, 0}),
                         [](const ::testing::TestParamInfo<Template>& info) {
                           return info.param.rigFile.substr(0, info.param.rigFile.find('.'));
                         });

TEST(RigTemplateFiles, FigureJsonIsTheFiguresSkeleton) {
  // rigs/figure.json is data made from figureSkeleton() (rounded to millimetres, radius
  // 0.6 of the thinner end of each capsule); it must not drift from the figure's design.
  const Rig rig = templateRig("figure.json");
  const std::vector<FigureBone> bones = figureSkeleton();
  ASSERT_EQ(rig.handles.size(), bones.size());
  for (std::size_t i = 0; i < bones.size(); ++i) {
    const RigHandle& h = rig.handles[i];
    const FigureBone& b = bones[i];
    EXPECT_EQ(h.name, b.name);
    EXPECT_EQ(h.parent < 0 ? std::string() : rig.handles[h.parent].name, b.parent) << b.name;
    EXPECT_LE((h.head - b.head).cwiseAbs().maxCoeff(), 5e-4f) << b.name;
    EXPECT_LE((h.tail - b.tail).cwiseAbs().maxCoeff(), 5e-4f) << b.name;
    EXPECT_NEAR(h.radius, 0.6f * std::min(b.radius, b.tailRadius), 5e-4f) << b.name;
  }
}

TEST(RigTemplateFiles, GenericTemplatesAreMirrorSymmetric) {
  for (const char* file : {"biped.json", "quadruped.json", "figure.json"}) {
    const Rig rig = templateRig(file);
    for (int i = 0; i < int(rig.handles.size()); ++i) {
      const RigHandle& h = rig.handles[i];
      const int m = mirrorOf(rig, i);
      if (m < 0) {
        EXPECT_NEAR(rig.symmetry.signedDistance(h.head), 0.0f, 1e-6f) << file << ": " << h.name << " is off the plane";
        continue;
      }
      const RigHandle& other = rig.handles[m];
      EXPECT_LE((rig.symmetry.reflect(h.head) - other.head).norm(), 1e-3f) << file << ": " << h.name;
      EXPECT_LE((rig.symmetry.reflect(h.tail) - other.tail).norm(), 1e-3f) << file << ": " << h.name;
      EXPECT_FLOAT_EQ(h.radius, other.radius) << file << ": " << h.name;
    }
  }
}

// ---- Fitting a template to a mesh (rig_fit.h) ----

/// Every head and tail of the fitted rig inside `mesh` by winding number, and no chain failed.
void expectInside(const FitResult& fit, const Mesh& mesh, const std::string& what) {
  for (const ChainReport& chain : fit.chains)
    EXPECT_NE(chain.status, ChainStatus::Failed)
        << what << ": chain " << chain.name << " failed: " << (chain.problems.empty() ? "" : chain.problems.front());
  int inside = 0, joints = 0;
  for (const RigHandle& h : fit.rig.handles)
    for (const Eigen::Vector3f& p : {h.head, h.tail}) {
      const double w = windingNumber(mesh, toD(p));
      ++joints;
      inside += w > 0.5;
      EXPECT_GT(w, 0.5) << what << ": " << h.name << " at " << p.transpose() << " is outside (winding number " << w << ")";
    }
  std::cout << "[ fit      ] " << what << ": " << inside << " of " << joints << " heads and tails inside, "
            << fit.failedChains() << " chains failed, " << fit.warningChains() << " warn\n";
}

const Handle& handle(const Rig& rig, const std::string& name) {
  const int i = rig.find(name);
  EXPECT_GE(i, 0) << name;
  return rig.handles.at(std::max(i, 0));
}

/// Legs below the hips, knees above the feet, head beyond the chest, arms out to the sides.
void expectBipedStructure(const FitResult& fit, const std::string& what) {
  const Rig& rig = fit.rig;
  const CharacterFrame& f = fit.frame;
  const auto height = [&](const Eigen::Vector3f& p) { return f.up.dot(p); };
  const auto across = [&](const Eigen::Vector3f& p) { return rig.symmetry.signedDistance(p); };
  const Handle& hips = handle(rig, "hips");
  // The head beyond the chest from the hips: above it, or ahead where it hangs forward (the armadillo's).
  EXPECT_GT((handle(rig, "head").tail - hips.head).norm(), (handle(rig, "chest").tail - hips.head).norm()) << what;
  EXPECT_GT(height(handle(rig, "chest").tail), height(hips.head)) << what;
  for (const char* side : {".L", ".R"}) {
    const std::string s = side;
    const float sign = s == ".L" ? 1.0f : -1.0f;
    const Handle &thigh = handle(rig, "thigh" + s), &shin = handle(rig, "shin" + s), &foot = handle(rig, "foot" + s);
    EXPECT_LT(height(thigh.tail), height(hips.head)) << what << ": knee" << s << " not below the hips";
    EXPECT_LT(height(shin.tail), height(thigh.tail)) << what << ": ankle" << s << " not below the knee";
    EXPECT_LT(height(foot.tail), height(thigh.tail)) << what << ": foot" << s << " not below the knee";
    EXPECT_GT(sign * across(thigh.tail), 0.0f) << what << ": knee" << s << " on the wrong side";
    const Handle &shoulder = handle(rig, "shoulder" + s), &hand = handle(rig, "hand" + s);
    EXPECT_GT(sign * across(hand.tail), sign * across(shoulder.tail)) << what << ": hand" << s << " not out to the side";
    EXPECT_GT(sign * across(hand.tail), sign * across(thigh.tail)) << what << ": hand" << s << " not beside the body";
    EXPECT_GT(height(shoulder.tail), height(thigh.tail)) << what << ": shoulder" << s << " below the knee";
  }
}

TEST(FitTemplate, BipedFitsTheHumanArmadilloAndFigure) {
  const Rig biped = templateRig("biped.json");
  for (const char* meshName : {"human_man.obj", "armadillo.obj", "figure"}) {
    const Mesh& mesh = meshFor(meshName);
    const FitResult fit = fitRig(biped, mesh);
    ASSERT_EQ(fit.rig.handles.size(), biped.handles.size());
    EXPECT_TRUE(fit.shapeProblem.empty()) << meshName << ": " << fit.shapeProblem;
    expectInside(fit, mesh, meshName);
    expectBipedStructure(fit, meshName);
    // Names, hierarchy and the rest of the template carry over.
    for (std::size_t i = 0; i < biped.handles.size(); ++i) {
      EXPECT_EQ(fit.rig.handles[i].name, biped.handles[i].name);
      EXPECT_EQ(fit.rig.handles[i].parent, biped.handles[i].parent);
    }
    // Y-up meshes keep the template's up, and these face +Z as the template does.
    EXPECT_GT(fit.frame.up.y(), 0.99f) << meshName;
    EXPECT_GT(fit.frame.forward.z(), 0.95f) << meshName;
    EXPECT_NO_THROW(validateRig(fit.rig, meshName));
  }
}

TEST(FitTemplate, HumanArmsAreFollowedIntoTheTPose) {
  // The biped's arms hang 28 degrees down; the human holds them level: the fitted hands
  // reach out past the elbows at shoulder height, where the human's are.
  const FitResult fit = fitRig(templateRig("biped.json"), meshFor("human_man.obj"));
  for (const char* side : {".L", ".R"}) {
    const Handle& hand = handle(fit.rig, std::string("hand") + side);
    EXPECT_GT(std::abs(hand.tail.x()), 0.7f) << side;
    EXPECT_NEAR(hand.tail.y(), 1.44f, 0.06f) << side;
  }
}

TEST(FitTemplate, FigureTemplateOnItsOwnMeshStaysNear) {
  // A template fitted to the very mesh it was made for lands near where it was authored.
  const Rig figure = templateRig("figure.json");
  const FitResult fit = fitRig(figure, meshFor("figure"));
  expectInside(fit, meshFor("figure"), "figure.json on the figure");
  double total = 0.0;
  for (std::size_t i = 0; i < figure.handles.size(); ++i)
    total +=
        (fit.rig.handles[i].head - figure.handles[i].head).norm() + (fit.rig.handles[i].tail - figure.handles[i].tail).norm();
  EXPECT_LT(total / double(2 * figure.handles.size()), 0.12) << "mean joint displacement";
}

float chainLength(const Rig& rig) {
  float length = 0.0f;
  for (const RigHandle& h : rig.handles) length += (h.tail - h.head).norm();
  return length;
}

void expectQuadrupedStructure(const FitResult& fit, const std::string& what) {
  const Rig& rig = fit.rig;
  const CharacterFrame& f = fit.frame;
  const auto height = [&](const Eigen::Vector3f& p) { return f.up.dot(p); };
  const auto ahead = [&](const Eigen::Vector3f& p) { return f.forward.dot(p); };
  const Handle &hips = handle(rig, "hips"), &chest = handle(rig, "chest");
  const float legLength = (handle(rig, "shin.L").tail - handle(rig, "thigh.L").head).norm();
  EXPECT_GT(ahead(chest.tail), ahead(hips.head)) << what << ": the spine runs backwards";
  EXPECT_GT(ahead(handle(rig, "head").tail), ahead(chest.tail)) << what;
  EXPECT_LT(ahead(handle(rig, "tail.001").tail), ahead(hips.head)) << what;
  for (const char* side : {".L", ".R"}) {
    const std::string s = side;
    const float sign = s == ".L" ? 1.0f : -1.0f;
    for (const char* leg : {"forearm", "shin"}) {
      const Handle& lower = handle(rig, leg + s);
      EXPECT_LT(height(lower.tail), height(hips.head) - 0.4f * legLength) << what << ": " << leg << s << " not down";
      EXPECT_GT(sign * rig.symmetry.signedDistance(lower.tail), 0.0f) << what << ": " << leg << s << " on the wrong side";
    }
    EXPECT_GT(ahead(handle(rig, "forearm" + s).tail), ahead(handle(rig, "shin" + s).tail)) << what << ": front leg" << s;
  }
}

TEST(FitTemplate, QuadrupedFitsAFourLeggedMesh) {
  const Rig quadruped = templateRig("quadruped.json");
  const Mesh& mesh = meshFor("quadruped");
  const FitResult fit = fitRig(quadruped, mesh);
  expectInside(fit, mesh, "capsule quadruped");
  expectQuadrupedStructure(fit, "capsule quadruped");

  // The same animal at half the size, turned to face +X: found by its structure.
  Mesh turned = mesh;
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(float(std::numbers::pi) / 2.0f, Eigen::Vector3f::UnitY()).toRotationMatrix();
  for (Eigen::Vector3f& p : turned.positions) p = 0.5f * (turn * p) + Eigen::Vector3f(3.0f, 1.0f, -2.0f);
  const FitResult turnedFit = fitRig(quadruped, turned);
  expectInside(turnedFit, turned, "turned quadruped");
  expectQuadrupedStructure(turnedFit, "turned quadruped");
  EXPECT_GT(turnedFit.frame.forward.x(), 0.95f) << "faces +X";
  EXPECT_NEAR(chainLength(turnedFit.rig), 0.5f * chainLength(fit.rig), 0.05f * chainLength(fit.rig));
}

TEST(FitTemplate, FindsTheUpOfAnUpsideDownZAxisMesh) {
  // The human turned head-down along -Z and doubled: the frame's up is -Z, its left stays
  // on the human's left (+X), and the fit matches the Y-up one.
  const Mesh& human = meshFor("human_man.obj");
  Mesh turned = human;
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(-float(std::numbers::pi) / 2.0f, Eigen::Vector3f::UnitX()).toRotationMatrix();
  for (Eigen::Vector3f& p : turned.positions) p = 2.0f * (turn * p) + Eigen::Vector3f(1.0f, 2.0f, 3.0f);
  const FitResult fit = fitRig(templateRig("biped.json"), turned);
  EXPECT_LT(fit.frame.up.z(), -0.99f);
  EXPECT_GT(fit.rig.symmetry.normal.x(), 0.99f) << "left is the human's left";
  expectInside(fit, turned, "upside-down human");
  expectBipedStructure(fit, "upside-down human");
  // The user's up wins over the structure's.
  FitOptions yUp;
  yUp.up = UpAxis::PosY;
  EXPECT_GT(fitRig(templateRig("biped.json"), human, yUp).frame.up.y(), 0.999f);
}

TEST(FitTemplate, MarkersPutTheirJointsWhereTheUserClicked) {
  // A wrist marker halfway along the human's left forearm: the hand's head goes there
  // (the elbow and shoulder between it and the body), the other arm is left alone.
  const Mesh& human = meshFor("human_man.obj");
  const Rig biped = templateRig("biped.json");
  const FitResult plain = fitRig(biped, human);
  const Handle& forearm = handle(plain.rig, "forearm.L");
  const Eigen::Vector3f wrist = 0.5f * (forearm.head + forearm.tail);
  FitOptions options;
  options.markers.points["wrist.L"] = wrist;
  const FitResult marked = fitRig(biped, human, options);
  EXPECT_LT((handle(marked.rig, "hand.L").head - wrist).norm(), 0.03f);
  EXPECT_LT((handle(marked.rig, "hand.R").head - handle(plain.rig, "hand.R").head).norm(), 1e-4f);
  expectInside(marked, human, "human with a wrist marker");
}

TEST(FitTemplate, ErrorsNameWhatIsWrong) {
  const Rig biped = templateRig("biped.json");
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const RigError& e) {
      return std::string(e.what());
    }
    return std::string("no RigError");
  };
  Rig empty;
  empty.name = "nothing";
  EXPECT_EQ(message([&] { fitRig(empty, meshFor("quadruped")); }), "template 'nothing': has no handles to fit");
  FitOptions bad;
  bad.radiusFraction = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(message([&] { fitRig(biped, meshFor("quadruped"), bad); }),
            "fitting rig 'biped': the radius fraction must be a positive number");
}

}  // namespace
}  // namespace posemls
