#pragma once
// Small meshes built in code for the engine's property tests.

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "posemls/mesh/mesh.h"
#include "posemls/rig/rig.h"

namespace posemls::test {

/// A grid over (s, t) in [0,1]^2 with `ns` x `nt` vertices mapped through `place`.
template <class Place>
Mesh gridMesh(int ns, int nt, Place place) {
  Mesh mesh;
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nt; ++j) mesh.positions.push_back(place(float(i) / float(ns - 1), float(j) / float(nt - 1)));
  auto id = [&](int i, int j) { return std::uint32_t(i * nt + j); };
  for (int i = 0; i + 1 < ns; ++i)
    for (int j = 0; j + 1 < nt; ++j) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh;
}

/// A square bar along +x from 0 to `length` with half-width `half`: its four sides as a
/// tube of quads (open ends), `segments` rings along x.
/// The unit-corner tetrahedron, wound outward.
inline Mesh tetrahedron() {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

inline Mesh barMesh(float length, float half, int segments) {
  return gridMesh(segments + 1, 33, [&](float s, float t) {
    const float angle = t * 2.0f * float(M_PI);
    // A round tube: the twist test reads angles about the axis.
    return Eigen::Vector3f(s * length, half * std::cos(angle), half * std::sin(angle));
  });
}

/// A unit sphere, latitude/longitude grid (poles repeated: fine for property tests).
inline Mesh sphereMesh(int rings, int sectors, float radius = 1.0f) {
  return gridMesh(rings, sectors, [&](float s, float t) {
    const float theta = s * float(M_PI), phi = t * 2.0f * float(M_PI);
    return Eigen::Vector3f(radius * std::sin(theta) * std::cos(phi), radius * std::cos(theta),
                           radius * std::sin(theta) * std::sin(phi));
  });
}

/// A hairpin: a strip of width 1 folded into a U whose two arms (along -y, length 2) lie
/// `gap` apart in x: close in space, far apart along the surface.
inline Mesh hairpinMesh(float gap, int alongArm = 40, int across = 6) {
  const int bend = 20;
  const int ns = 2 * alongArm + bend;
  const float radius = gap / 2.0f;
  return gridMesh(ns, across, [&](float s, float t) {
    const float u = s * float(ns - 1);
    const float z = t - 0.5f;
    if (u <= alongArm - 1) {  // arm A at x = -radius, from y = -2 up to 0
      return Eigen::Vector3f(-radius, -2.0f + 2.0f * u / float(alongArm - 1), z);
    }
    if (u >= alongArm + bend) {  // arm B at x = +radius, from y = 0 down to -2
      const float k = (u - float(alongArm + bend)) / float(alongArm - 1);
      return Eigen::Vector3f(radius, -2.0f * k, z);
    }
    const float a = float(M_PI) * (u - float(alongArm - 1)) / float(bend + 1);  // the bend: a half circle above y = 0
    return Eigen::Vector3f(-radius * std::cos(a), radius * std::sin(a), z);
  });
}

/// A random rig of `count` handles (mixed types) inside the box [lo, hi], random parents
/// among earlier handles. Deterministic for a seed.
inline Rig randomRig(unsigned seed, int count, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                     float ellipsoidFraction = 0.5f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto inBox = [&] { return Eigen::Vector3f(lo + (hi - lo).cwiseProduct(Eigen::Vector3f(u(rng), u(rng), u(rng)))); };
  const float size = (hi - lo).norm();
  Rig rig;
  rig.name = "random" + std::to_string(seed);
  for (int i = 0; i < count; ++i) {
    RigHandle h;
    h.name = "h" + std::to_string(i);
    h.head = inBox();
    if (u(rng) < ellipsoidFraction) {
      h.type = HandleType::Ellipsoid;
      h.tail = h.head + 0.25f * size * Eigen::Vector3f(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f);
    } else {
      h.tail = h.head;
    }
    h.radius = size * (0.02f + 0.05f * u(rng));
    h.parent = i == 0 ? -1 : int(u(rng) * float(i)) - (u(rng) < 0.2f ? i : 0);
    if (h.parent < 0) h.parent = -1;
    rig.handles.push_back(h);
  }
  return rig;
}

/// A random rotation (uniform axis, angle up to `maxAngle` radians).
inline Eigen::Quaternionf randomRotation(std::mt19937& rng, float maxAngle) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Eigen::Vector3f axis(n(rng), n(rng), n(rng));
  return Eigen::Quaternionf(Eigen::AngleAxisf(maxAngle * u(rng), axis.normalized()));
}

}  // namespace posemls::test
