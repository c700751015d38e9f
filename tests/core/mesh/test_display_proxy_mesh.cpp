// The display proxy's parts in core: the parallel vertex normals, the decimated subset of
// rest vertices (OpenMesh's Decimater), and a deformer over a subset of the vertices.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <span>
#include <thread>
#include <tuple>

#include "hard_meshes.h"
#include "posemls/mesh/decimate.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mesh/mesh_queries.h"
#include "posemls/mesh/vertex_normals.h"
#include "posemls/mls/deformer.h"
#include "posemls/rig/pose.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace posemls {
namespace {

/// The armadillo (not made for the test), turned and mirrored so no axis is special.
Mesh armadillo() {
  Mesh mesh = loadMesh(test::sharedMesh("armadillo_14k.obj"));
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()).toRotationMatrix();
  for (auto& p : mesh.positions) p = turn * Eigen::Vector3f(-p.x(), p.y(), p.z());
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);  // mirrored: keep the outward winding
  return mesh;
}

TEST(VertexNormals, MatchTheSerialNormalsOnAPosedMesh) {
  const Mesh mesh = armadillo();
  std::vector<Eigen::Vector3f> moved = mesh.positions;
  for (std::size_t v = 0; v < moved.size(); ++v) moved[v] += 0.01f * Eigen::Vector3f(std::sin(float(v)), 0, 0);
  std::vector<Eigen::Vector3f> serial, parallel;
  computeVertexNormals(moved, mesh.triangles, serial);
  const VertexNormals index(mesh.triangles, mesh.positions);
  index.compute(moved, parallel);
  ASSERT_EQ(parallel.size(), serial.size());
  float worst = 0.0f;
  for (std::size_t v = 0; v < serial.size(); ++v) worst = std::max(worst, (parallel[v] - serial[v]).norm());
  EXPECT_LT(worst, 1e-5f);
}

// One index serves the GUI thread and the weights' worker at once: their calls must not
// share scratch (TSan runs this too: "Threaded").
TEST(VertexNormals, ThreadedCallsOnOneIndexDoNotMix) {
  const Mesh mesh = armadillo();
  const VertexNormals index(mesh.triangles, mesh.positions);
  std::vector<std::vector<Eigen::Vector3f>> poses(2, mesh.positions), expected(2);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    poses[0][v] += 0.02f * Eigen::Vector3f(std::sin(float(v)), 0, 0);
    poses[1][v] += 0.02f * Eigen::Vector3f(0, std::cos(float(v)), 0);
  }
  for (int p = 0; p < 2; ++p) index.compute(poses[p], expected[p]);
  ASSERT_NE(expected[0], expected[1]);
  std::array<int, 2> mismatches{};
  std::vector<std::thread> threads;
  for (int p = 0; p < 2; ++p) {
    threads.emplace_back([&, p] {
      std::vector<Eigen::Vector3f> normals;
      for (int round = 0; round < 20; ++round) {
        index.compute(poses[std::size_t(p)], normals);
        if (normals != expected[std::size_t(p)]) ++mismatches[std::size_t(p)];
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(mismatches[0], 0);
  EXPECT_EQ(mismatches[1], 0);
}

TEST(VertexNormals, AnUnusedVertexGetsUnitZAndBadInputIsAnError) {
  Mesh mesh = test::sphereMesh(8, 12);
  mesh.positions.push_back({5, 5, 5});  // no triangle uses it
  const VertexNormals index(mesh.triangles, mesh.positions);
  std::vector<Eigen::Vector3f> normals;
  index.compute(mesh.positions, normals);
  EXPECT_EQ(normals.back(), Eigen::Vector3f::UnitZ());
  std::vector<Eigen::Vector3f> fewer(mesh.positions.begin(), mesh.positions.end() - 1);
  EXPECT_THROW(index.compute(fewer, normals), Error);
  EXPECT_THROW(VertexNormals(mesh.triangles, std::span(mesh.positions).first(3)), Error);
  // A non-finite rest position only changes the visiting order, not the result.
  std::vector<Eigen::Vector3f> odd = mesh.positions;
  odd[2] = Eigen::Vector3f(std::nanf(""), 0, std::numeric_limits<float>::infinity());
  std::vector<Eigen::Vector3f> again;
  VertexNormals(mesh.triangles, odd).compute(mesh.positions, again);
  EXPECT_EQ(again, normals);
}

// A mesh in pieces (split along a plane, the seam's vertices copied, as a multi-piece
// character or a glTF's UV seams come): welded, both sides of the seam get the normal of
// the whole surface, so the seam shades as no line; without, they differ (the dark line).
TEST(VertexNormals, WeldedSeamsShadeAsTheWholeSurface) {
  const Mesh whole = armadillo();
  const Mesh pieces = test::splitByPlane(whole, Eigen::Vector3f::UnitX(), 0.02f);
  ASSERT_GT(pieces.vertexCount(), whole.vertexCount() + 50);  // a seam of copied vertices
  std::vector<Eigen::Vector3f> moved = pieces.positions;
  for (Eigen::Vector3f& p : moved) p += 0.02f * Eigen::Vector3f(0, std::sin(3.0f * p.y()), 0);  // a pose: both sides alike
  std::vector<Eigen::Vector3f> wholeMoved(moved.begin(), moved.begin() + std::ptrdiff_t(whole.vertexCount()));
  std::vector<Eigen::Vector3f> reference, welded, apart;
  VertexNormals(whole.triangles, whole.positions).compute(wholeMoved, reference);
  VertexNormals(pieces.triangles, pieces.positions, true).compute(moved, welded);
  VertexNormals(pieces.triangles, pieces.positions).compute(moved, apart);
  // Each copy at vertex index >= whole's count: where is its original?
  std::map<std::array<float, 3>, std::uint32_t> original;
  for (std::uint32_t v = 0; v < whole.vertexCount(); ++v)
    original[{whole.positions[v].x(), whole.positions[v].y(), whole.positions[v].z()}] = v;
  std::vector<bool> used(pieces.vertexCount(), false);
  for (const Triangle& t : pieces.triangles)
    for (std::uint32_t v : t) used[v] = true;
  float worstWelded = 0.0f, worstApart = 0.0f;
  std::size_t seam = 0;
  for (std::size_t v = whole.vertexCount(); v < pieces.vertexCount(); ++v) {
    const Eigen::Vector3f& p = pieces.positions[v];
    const std::uint32_t o = original.at({p.x(), p.y(), p.z()});
    if (!used[o]) continue;  // wholly on the far side: only its copy is used
    ++seam;
    for (std::size_t side : {std::size_t(o), v}) {
      worstWelded = std::max(worstWelded, (welded[side] - reference[o]).norm());
      worstApart = std::max(worstApart, (apart[side] - reference[o]).norm());
    }
  }
  EXPECT_GT(seam, 50u);
  EXPECT_LT(worstWelded, 1e-4f);
  EXPECT_GT(worstApart, 0.2f);  // the two sides' own normals: what showed as a line
  // Away from the seam, welding changes nothing.
  for (std::size_t v = 0; v < whole.vertexCount(); ++v) {
    if (used[v] && std::abs(whole.positions[v].x() - 0.02f) > 0.05f) {
      ASSERT_LT((welded[v] - reference[v]).norm(), 1e-5f) << v;
    }
  }
}

/// `proxy` is a closed genus-0 simplification of the closed genus-0 `mesh` near `target`
/// vertices: a subset of its rest vertices, every edge between two triangles, its box kept.
void expectClosedProxyOf(const Mesh& mesh, const DecimatedMesh& proxy, std::size_t target) {
  EXPECT_LE(proxy.mesh.vertexCount(), target);
  EXPECT_GE(proxy.mesh.vertexCount(), target - target / 20);
  ASSERT_EQ(proxy.sourceVertex.size(), proxy.mesh.vertexCount());
  for (std::size_t i = 0; i < proxy.sourceVertex.size(); ++i) {
    ASSERT_LT(proxy.sourceVertex[i], mesh.vertexCount());
    if (i > 0) {
      EXPECT_LT(proxy.sourceVertex[i - 1], proxy.sourceVertex[i]);
    }
    EXPECT_EQ(proxy.mesh.positions[i], mesh.positions[proxy.sourceVertex[i]]);  // collapses move no vertex
  }
  // A closed genus-0 surface stays one: every edge between two triangles (no crack
  // where pieces meet), V - E + F = 2.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const Triangle& t : proxy.mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_LT(t[std::size_t(k)], proxy.mesh.vertexCount());
      const std::uint32_t a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::size_t unshared = 0;
  for (const auto& [edge, uses] : edges) unshared += uses != 2;
  EXPECT_EQ(unshared, 0u);
  EXPECT_EQ(long(proxy.mesh.vertexCount()) - long(edges.size()) + long(proxy.mesh.triangles.size()), 2);
  // Its shape is the mesh's: the same bounding box to a few percent of the diagonal.
  const BoundingBox a = boundingBox(mesh.positions), b = boundingBox(proxy.mesh.positions);
  EXPECT_LT((a.min - b.min).norm() + (a.max - b.max).norm(), 0.05f * a.diagonal());
}

TEST(Decimate, KeepsASubsetOfTheRestVerticesNearTheTarget) {
  const Mesh mesh = armadillo();
  expectClosedProxyOf(mesh, decimateMesh(mesh, 2000), 2000);
}

// A big mesh is simplified a piece at a time (bounded memory): forced here on the turned
// and mirrored armadillo in five pieces, the result must be as whole as the one-piece
// proxy, with one progress over all the pieces.
TEST(Decimate, InPiecesTheSeamsCloseAndTheShapeIsKept) {
  const Mesh mesh = armadillo();
  const std::size_t pieceVertices = mesh.vertexCount() / 5 + 1;
  const DecimatedMesh pieced = decimateMesh(mesh, 2000, {}, pieceVertices);
  expectClosedProxyOf(mesh, pieced, 2000);
  // About as close to the mesh as the proxy made in one piece: the rest vertices' mean
  // distance to it (every 25th vertex).
  const auto meanDistance = [&](const Mesh& proxy) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t v = 0; v < mesh.vertexCount(); v += 25, ++n) sum += distanceToMesh(proxy, mesh.positions[v].cast<double>());
    return sum / double(n);
  };
  const double single = meanDistance(decimateMesh(mesh, 2000).mesh), inPieces = meanDistance(pieced.mesh);
  EXPECT_LT(inPieces, 1.25 * single + 1e-6);
  EXPECT_LT(inPieces, 2e-3 * boundingBox(mesh.positions).diagonal());

  std::vector<double> reported;
  const DecimatedMesh small = decimateMesh(
      mesh, 300,
      [&](double f) {
        reported.push_back(f);
        return true;
      },
      pieceVertices);
  expectClosedProxyOf(mesh, small, 300);
  ASSERT_FALSE(reported.empty());
  EXPECT_TRUE(std::is_sorted(reported.begin(), reported.end())) << "one progress over all the pieces";
  EXPECT_EQ(reported.back(), 1.0);
  EXPECT_THROW(decimateMesh(
                   mesh, 300, [](double f) { return f < 0.5; }, pieceVertices),
               Cancelled);
}

/// The summed length of the edges only one triangle uses; fails on an edge of three or more.
double boundaryLength(const Mesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[std::size_t(k)], t[std::size_t((k + 1) % 3)])];
  double length = 0.0;
  for (const auto& [edge, uses] : edges) {
    EXPECT_LE(uses, 2) << "a non-manifold edge";
    if (uses == 1) length += double((mesh.positions[edge.first] - mesh.positions[edge.second]).norm());
  }
  return length;
}

// Open and in two components (holes cut, the body split at the waist, the cut's
// vertices doubled), in five pieces: the holes' and the cut's borders stay borders, no
// crack opens where the pieces meet (the borders' length stays the mesh's), no edge is
// shared by three triangles.
TEST(Decimate, InPiecesAnOpenSplitMeshKeepsItsBordersAndNoMore) {
  const Mesh closed = armadillo();
  const BoundingBox box = boundingBox(closed.positions);
  const Eigen::Vector3f centre = box.center();
  Mesh mesh =
      test::withHoles(closed, {closed.positions[100], closed.positions[5000], closed.positions[9000]}, 0.04f * box.diagonal());
  mesh = test::splitByPlane(mesh, Eigen::Vector3f(0.3f, 1.0f, 0.2f).normalized(),
                            Eigen::Vector3f(0.3f, 1.0f, 0.2f).normalized().dot(centre));
  const double borders = boundaryLength(mesh);
  ASSERT_GT(borders, 0.1 * double(box.diagonal()));
  const DecimatedMesh pieced = decimateMesh(mesh, 2000, {}, mesh.vertexCount() / 5 + 1);
  EXPECT_LE(pieced.mesh.vertexCount(), 2000u);
  EXPECT_GE(pieced.mesh.vertexCount(), 1800u);
  for (std::size_t i = 0; i < pieced.sourceVertex.size(); ++i)
    ASSERT_EQ(pieced.mesh.positions[i], mesh.positions[pieced.sourceVertex[i]]);
  const double kept = boundaryLength(pieced.mesh);
  EXPECT_GT(kept, 0.8 * borders) << "a border was closed or lost";
  EXPECT_LT(kept, 1.1 * borders) << "a crack opened where pieces meet";
}

/// How many of the proxy's triangles face away from the surface they stand for (their
/// normal against the full mesh's normals at their three vertices), and how many of its
/// vertex normals point the other way from the full mesh's: each is a dark speck in the view.
struct ProxyFlips {
  std::size_t facesAway = 0, normalsReversed = 0;
};

ProxyFlips flipsOf(const Mesh& mesh, const DecimatedMesh& proxy) {
  std::vector<Eigen::Vector3f> full, own;
  VertexNormals(mesh.triangles, mesh.positions).compute(mesh.positions, full);
  VertexNormals(proxy.mesh.triangles, proxy.mesh.positions).compute(proxy.mesh.positions, own);
  ProxyFlips flips;
  for (const Triangle& t : proxy.mesh.triangles) {
    const auto& p = proxy.mesh.positions;
    const Eigen::Vector3f face = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    const Eigen::Vector3f surface = full[proxy.sourceVertex[t[0]]] + full[proxy.sourceVertex[t[1]]] + full[proxy.sourceVertex[t[2]]];
    if (face.dot(surface) < 0.0f) ++flips.facesAway;
  }
  for (std::size_t i = 0; i < own.size(); ++i)
    if (own[i].dot(full[proxy.sourceVertex[i]]) < 0.0f) ++flips.normalsReversed;
  return flips;
}

// Issue 34 item 6: quadrics alone folded thin parts over (the 43k armadillo's 10k proxy:
// 1,525 of 19,996 triangles faced away, 112 vertex normals reversed; at 692k, 2,535 and
// 256), drawn as dark specks while dragging. Collapses that turn a face too far are refused.
TEST(Decimate, TheProxyFacesTheWayTheSurfaceDoes) {
  const Mesh turned = armadillo();
  const Mesh full = loadMesh(test::sharedMesh("armadillo.obj"));
  for (const auto& [mesh, target, pieces] : {std::tuple{&turned, 2000, 1}, std::tuple{&full, 10000, 1}, std::tuple{&full, 4000, 3}}) {
    const DecimatedMesh proxy = decimateMesh(*mesh, std::size_t(target), {}, mesh->vertexCount() / std::size_t(pieces) + 1);
    ASSERT_GE(proxy.mesh.vertexCount(), std::size_t(target) * 9 / 10) << "the refused collapses still reach the target";
    const ProxyFlips flips = flipsOf(*mesh, proxy);
    SCOPED_TRACE(std::to_string(mesh->vertexCount()) + " vertices to " + std::to_string(target) + " in " + std::to_string(pieces));
    EXPECT_LT(flips.facesAway, proxy.mesh.triangles.size() / 500) << "of " << proxy.mesh.triangles.size() << " triangles";
    EXPECT_LE(flips.normalsReversed, proxy.mesh.vertexCount() / 2000) << "of " << proxy.mesh.vertexCount() << " vertices";
  }
}

TEST(Decimate, BadInputAndCancelling) {
  EXPECT_THROW(decimateMesh(Mesh{}, 100), Error);
  const Mesh sphere = test::sphereMesh(30, 40);
  EXPECT_THROW(decimateMesh(sphere, 3), Error);
  EXPECT_THROW(decimateMesh(sphere, 100, [](double fraction) { return fraction < 0.5; }), Cancelled);
  // A target above the vertex count simplifies nothing.
  EXPECT_EQ(decimateMesh(sphere, 100000).mesh.triangles.size(), sphere.triangles.size());
}

TEST(SubsetDeformer, EvaluatesTheSubsetExactlyAsTheFullDeformer) {
  const Mesh mesh = armadillo();
  const BoundingBox box = boundingBox(mesh.positions);
  const Rig rig = test::randomRig(7, 5, box.min, box.max);
  std::mt19937 rng(11);
  Pose pose = Pose::rest(rig.handles.size());
  for (auto& local : pose.locals) {
    local.rotation = test::randomRotation(rng, 0.6f);
    local.translation = 0.02f * box.diagonal() * Eigen::Vector3f::Random();
  }
  const std::vector<std::uint32_t> subset = decimateMesh(mesh, 1500).sourceVertex;
  for (TransformMode mode : {TransformMode::Rigid, TransformMode::RigidFast, TransformMode::Affine})
    for (float reach : {0.0f, 2.0f}) {  // the reach's factors are gathered with the weights
      DeformOptions options;
      options.mode = mode;
      options.weights.reach = reach;
      const Deformer full(mesh, rig.deformationHandles(), options);
      const Deformer part(full, subset);
      EXPECT_EQ(part.vertexCount(), subset.size());
      std::vector<Eigen::Vector3f> all(mesh.vertexCount()), some(subset.size());
      full.deform(poseRig(rig, pose), all);
      part.deform(poseRig(rig, pose), some);
      for (std::size_t i = 0; i < subset.size(); ++i)
        ASSERT_LT((some[i] - all[subset[i]]).norm(), 1e-6f) << modeName(mode) << " reach " << reach;
    }
  const Deformer full(mesh, rig.deformationHandles());
  const std::vector<std::uint32_t> bad{0, std::uint32_t(mesh.vertexCount())};
  EXPECT_THROW(Deformer(full, bad), SolveError);
}

}  // namespace
}  // namespace posemls
