#pragma once
// The hard-mesh corpus: variants of meshes the tests did not make (the shared meshes, the
// figure) as real users' files come: turned to Z-up or X-up, mirrored (so wound
// inside-out), rescaled, moved far from the origin, subdivided, with holes cut, split
// into pieces, remeshed into quads and read back from an OBJ file, exploded into a
// triangle soup.

#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"
#include "posemls/mesh/mesh_io.h"
#include "test_paths.h"

namespace posemls::test {

inline Mesh transformed(Mesh mesh, const std::function<Eigen::Vector3f(const Eigen::Vector3f&)>& f) {
  for (Eigen::Vector3f& p : mesh.positions) p = f(p);
  return mesh;
}

/// Turned so the mesh's +Y points along `up` (`up` a unit coordinate axis).
inline Mesh turnedUp(const Mesh& mesh, const Eigen::Vector3f& up) {
  const Eigen::Matrix3f r = Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitY(), up).toRotationMatrix();
  return transformed(mesh, [&](const Eigen::Vector3f& p) { return Eigen::Vector3f(r * p); });
}

/// Mirrored across x = 0 with the faces as they are: every face is now wound inside-out.
inline Mesh mirroredX(const Mesh& mesh) {
  return transformed(mesh, [](const Eigen::Vector3f& p) { return Eigen::Vector3f(-p.x(), p.y(), p.z()); });
}

/// Every face whose centroid lies within `radius` of one of `centres` removed.
inline Mesh withHoles(Mesh mesh, const std::vector<Eigen::Vector3f>& centres, float radius) {
  std::vector<Triangle> kept;
  for (const Triangle& t : mesh.triangles) {
    const Eigen::Vector3f c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0f;
    bool cut = false;
    for (const auto& centre : centres) cut = cut || (c - centre).norm() < radius;
    if (!cut) kept.push_back(t);
  }
  mesh.triangles = std::move(kept);
  return mesh;
}

/// Split into two pieces by the plane n.x = d: the faces on the far side get their own
/// copies of their vertices, so the mesh is two open components meeting at the cut.
inline Mesh splitByPlane(Mesh mesh, const Eigen::Vector3f& n, float d) {
  std::map<std::uint32_t, std::uint32_t> copy;
  for (Triangle& t : mesh.triangles) {
    const Eigen::Vector3f c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0f;
    if (n.dot(c) <= d) continue;
    for (std::uint32_t& v : t) {
      auto [it, added] = copy.try_emplace(v, std::uint32_t(mesh.positions.size()));
      if (added) mesh.positions.push_back(mesh.positions[v]);
      v = it->second;
    }
  }
  return mesh;
}

/// A triangle soup, as three.js's exporter writes one: every triangle its own three
/// vertices, in triangle order (unused vertices dropped).
inline Mesh triangleSoup(const Mesh& mesh) {
  Mesh soup;
  soup.positions.reserve(3 * mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    const auto first = std::uint32_t(soup.positions.size());
    for (std::uint32_t v : t) soup.positions.push_back(mesh.positions[v]);
    soup.triangles.push_back({first, first + 1, first + 2});
  }
  return soup;
}

/// A flap, as clothing lies on a body: a copy of `body`'s triangles within `radius` of
/// `centre`, lifted off the skin along its normals by `lift` (mesh units), added as a
/// separate piece. `pairs` gets each copied vertex's (body vertex, flap vertex).
inline Mesh withFlap(const Mesh& body, const Eigen::Vector3f& centre, float radius, float lift,
                     std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  std::vector<Eigen::Vector3f> normals;
  computeVertexNormals(body.positions, body.triangles, normals);
  Mesh mesh = body;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> copyOf(body.positions.size(), kNone);
  pairs.clear();
  for (const Triangle& t : body.triangles) {
    bool inside = true;
    for (std::uint32_t v : t) inside = inside && (body.positions[v] - centre).norm() <= radius;
    if (!inside) continue;
    Triangle copy;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t v = t[k];
      if (copyOf[v] == kNone) {
        copyOf[v] = std::uint32_t(mesh.positions.size());
        mesh.positions.push_back(body.positions[v] + lift * normals[v]);
        pairs.emplace_back(v, copyOf[v]);
      }
      copy[k] = copyOf[v];
    }
    mesh.triangles.push_back(copy);
  }
  return mesh;
}

/// One midpoint subdivision: each triangle into four (shared edges share their midpoint).
inline Mesh subdivided(const Mesh& mesh) {
  Mesh out;
  out.positions = mesh.positions;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
  const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::minmax(a, b);
    auto [it, added] = mid.try_emplace({key.first, key.second}, std::uint32_t(out.positions.size()));
    if (added) out.positions.push_back(0.5f * (mesh.positions[a] + mesh.positions[b]));
    return it->second;
  };
  for (const Triangle& t : mesh.triangles) {
    const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

/// Every triangle split into three quads (corner, two edge midpoints, centroid), written
/// as an OBJ of quad faces and read back through the loader, which triangulates them.
inline Mesh quadMeshThroughObj(const Mesh& mesh, const std::string& name) {
  std::vector<Eigen::Vector3f> points = mesh.positions;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
  const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::minmax(a, b);
    auto [it, added] = mid.try_emplace({key.first, key.second}, std::uint32_t(points.size()));
    if (added) points.push_back(0.5f * (mesh.positions[a] + mesh.positions[b]));
    return it->second;
  };
  std::string faces;
  char line[96];
  for (const Triangle& t : mesh.triangles) {
    const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    const auto g = std::uint32_t(points.size());
    points.push_back((mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0f);
    for (const auto& q : {std::array{t[0], ab, g, ca}, std::array{t[1], bc, g, ab}, std::array{t[2], ca, g, bc}}) {
      std::snprintf(line, sizeof line, "f %u %u %u %u\n", q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
      faces += line;
    }
  }
  // A folder per process and mesh: tests running at once must not share the file.
  const auto dir = scratchDir("hard_mesh_quads_" + std::to_string(getpid()) + "_" + name);
  const auto path = dir / "quads.obj";
  {
    std::ofstream out(path);
    for (const Eigen::Vector3f& p : points) {
      std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
      out << line;
    }
    out << faces;
  }
  Mesh loaded = loadMesh(path);
  std::filesystem::remove_all(dir);
  return loaded;
}

struct HardMesh {
  std::string name;
  Mesh mesh;
  Eigen::Vector3f up;  ///< where the original +Y points now
  bool insideOut;      ///< wound inside-out
  bool closed;         ///< still closed (no holes, no cut)
};

/// The corpus from one Y-up, outward mesh `base` of height `height`.
inline std::vector<HardMesh> hardMeshes(const std::string& name, const Mesh& base) {
  const BoundingBox box = boundingBox(base.positions);
  const Eigen::Vector3f size = box.max - box.min, centre = box.center();
  std::vector<HardMesh> corpus;
  const Eigen::Vector3f y = Eigen::Vector3f::UnitY();
  corpus.push_back({name + " z-up", turnedUp(base, Eigen::Vector3f::UnitZ()), Eigen::Vector3f::UnitZ(), false, true});
  corpus.push_back({name + " -z-up", turnedUp(base, -Eigen::Vector3f::UnitZ()), -Eigen::Vector3f::UnitZ(), false, true});
  corpus.push_back({name + " x-up", turnedUp(base, Eigen::Vector3f::UnitX()), Eigen::Vector3f::UnitX(), false, true});
  corpus.push_back({name + " mirrored", mirroredX(base), y, true, true});
  corpus.push_back(
      {name + " z-up mirrored", mirroredX(turnedUp(base, Eigen::Vector3f::UnitZ())), Eigen::Vector3f::UnitZ(), true, true});
  corpus.push_back({name + " x1000", transformed(base, [](const Eigen::Vector3f& p) { return Eigen::Vector3f(1000.0f * p); }), y,
                    false, true});
  corpus.push_back({name + " x0.001", transformed(base, [](const Eigen::Vector3f& p) { return Eigen::Vector3f(0.001f * p); }), y,
                    false, true});
  const Eigen::Vector3f far = 1000.0f * size.maxCoeff() * Eigen::Vector3f(1.0f, -0.5f, 0.25f);
  corpus.push_back(
      {name + " far", transformed(base, [&](const Eigen::Vector3f& p) { return Eigen::Vector3f(p + far); }), y, false, true});
  // Holes: the bottom cut away (like the scanned bunny's) and two small ones on the torso.
  const float r = 0.04f * size.maxCoeff();
  corpus.push_back({name + " holes",
                    withHoles(base,
                              {centre + Eigen::Vector3f(0, 0, 0.5f * size.z()), centre - Eigen::Vector3f(0, 0, 0.5f * size.z()),
                               centre + Eigen::Vector3f(0, 0.2f * size.y(), 0.5f * size.z())},
                              r),
                    y, false, false});
  corpus.push_back({name + " split", splitByPlane(base, y, centre.y()), y, false, false});
  corpus.push_back({name + " quads", quadMeshThroughObj(base, name), y, false, true});
  corpus.push_back({name + " soup mirrored", triangleSoup(mirroredX(base)), y, true, true});
  return corpus;
}

}  // namespace posemls::test
