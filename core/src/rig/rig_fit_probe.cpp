// Ray probing of the mesh for fitRig (the Snapper of rig_fit_internal.h): cross-sections
// and centring in them, bringing a point inside, and finding the direction of a limb.

#include "rig/rig_fit_internal.h"

#include "posemls/mesh/geometry.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace posemls::fit_detail {

Section Snapper::section(const Vec3& p, const Vec3& axis, float reach) const {
  const CrossSection c = probeCrossSection(grid_, p, axis, reach, std::max(2, options_.raysPerSection / 2));
  return {c.shift, c.closedPairs, c.openPairs, c.meanHalfChord};
}

Vec3 Snapper::centre(Vec3 p, const Vec3& axis, float reach, int iterations, float maxShift) const {
  const Vec3 start = p;
  for (int it = 0; it < iterations; ++it) {
    if (!inside(p)) break;
    const Section s = section(p, axis, reach);
    if (s.closedPairs == 0 || s.openPairs > 0) break;
    Vec3 q = p + s.shift;
    if ((q - start).norm() > maxShift) q = start + maxShift * (q - start).normalized();
    if (!inside(q)) q = p + 0.5f * s.shift;
    if (!inside(q)) break;
    p = q;
    if (s.shift.norm() < 1e-4f * reach) break;
  }
  return p;
}

bool Snapper::bringInside(Vec3& p, const Vec3& axis, float far, float radius) const {
  if (inside(p)) return true;
  Vec3 u, v;
  perpendicularBasis(axis, u, v);
  std::vector<Vec3> dirs = {axis, -axis};
  const int rays = std::max(4, options_.raysPerSection);
  for (int k = 0; k < rays; ++k) {
    const float angle = 2.0f * float(std::numbers::pi) * float(k) / float(rays);
    dirs.push_back(std::cos(angle) * u + std::sin(angle) * v);
  }
  float bestEntry = kInf;
  Vec3 best = p;
  for (const Vec3& d : dirs) {
    const std::vector<RayHit> hits = grid_.hits(p, d, far);
    if (hits.size() < 2 || hits[0].t >= bestEntry) continue;
    const Vec3 mid = p + 0.5f * (hits[0].t + hits[1].t) * d;
    if (!inside(mid)) continue;
    bestEntry = hits[0].t;
    best = mid;
  }
  if (std::isfinite(bestEntry)) {
    p = best;
    return true;
  }
  float distance = 0.0f;
  const Vec3 q = grid_.closestPoint(p, &distance);
  if (distance > 0.0f) {
    const Vec3 in = (q - p) / distance;
    for (float k : {0.5f, 0.25f, 0.1f, 0.03f}) {
      const Vec3 candidate = q + k * radius * in;
      if (inside(candidate)) {
        p = candidate;
        return true;
      }
    }
  }
  return false;
}

float Snapper::halfChord(const Vec3& p, const Vec3& axis, float reach, int pairs, float& open) const {
  Vec3 u, v;
  perpendicularBasis(axis, u, v);
  float sum = 0.0f;
  int closed = 0, openRays = 0;
  for (int k = 0; k < pairs; ++k) {
    const float angle = float(std::numbers::pi) * float(k) / float(pairs);
    const Vec3 d = std::cos(angle) * u + std::sin(angle) * v;
    const float a = exitDistance(p, d, reach), b = exitDistance(p, -d, reach);
    openRays += int(!std::isfinite(a)) + int(!std::isfinite(b));
    if (std::isfinite(a) && std::isfinite(b)) sum += 0.5f * (a + b), ++closed;
  }
  open = float(openRays) / float(2 * pairs);
  return closed > 0 ? sum / float(closed) : reach;
}

Vec3 Snapper::findDirection(const Vec3& head, const Vec3& guess, float length, float margin, float expected, float reach,
                            float& run, float* costOut) const {
  const float need = length + margin;
  Vec3 u, v;
  perpendicularBasis(guess, u, v);
  constexpr float kStep = 5.0f * float(std::numbers::pi) / 180.0f;
  constexpr int kRings = 12;  // to 60 degrees
  float bestCost = kInf, bestRun = -1.0f, longestRun = -1.0f;
  Vec3 best = guess, longest = guess;
  for (int ring = 0; ring <= kRings; ++ring) {
    const float theta = float(ring) * kStep;
    const int around = ring == 0 ? 1 : std::max(6, int(std::ceil(2.0f * float(std::numbers::pi) * std::sin(theta) / kStep)));
    for (int k = 0; k < around; ++k) {
      const float phi = 2.0f * float(std::numbers::pi) * (float(k) + 0.5f * float(ring % 2)) / float(around);
      const Vec3 d = (std::cos(theta) * guess + std::sin(theta) * (std::cos(phi) * u + std::sin(phi) * v)).normalized();
      const float r = std::min(exitDistance(head, d, need), need);
      if (r > longestRun + 1e-6f * need) longestRun = r, longest = d;
      if (r < need) continue;
      float open = 0.0f;
      const float chord = std::max(halfChord(head + 0.5f * length * d, d, reach, 4, open), 1e-6f * reach);
      const float cost = float(ring) / float(kRings) + std::abs(std::log(chord / expected)) + 2.0f * open;
      if (cost < bestCost) bestCost = cost, best = d, bestRun = r;
    }
  }
  if (bestRun >= 0.0f) {
    run = bestRun;
    if (costOut) *costOut = bestCost;
    return best;
  }
  run = longestRun;
  if (costOut) *costOut = 3.0f + 2.0f * (1.0f - std::max(0.0f, longestRun) / need);  // blocked: worse than any free way
  return longest;
}

}  // namespace posemls::fit_detail
