#pragma once
// The exact rigid fit of a block of vertices at once: the rotation R maximising
// tr(R^T C) for each vertex's 3x3 cross-covariance C, by QCP (Theobald 2005, Liu et al.
// 2010): the largest eigenvalue lambda of Horn's 4x4 quaternion matrix N(C) is the
// largest root of N's characteristic quartic, found by Newton's method from an upper
// bound, and the rotation's quaternion is a column of the adjugate of N - lambda I.
// Plain loops over the block that the compiler vectorises. Lanes where the top two
// eigenvalues nearly tie (nearly collinear handles) are redone with a 4x4 eigensolver.

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace posemls::kernels {

constexpr int kNewtonSteps = 4;          // from the bound below: enough for nearly every vertex
constexpr int kExtraNewtonSteps = 12;    // then for a block where some vertex has not converged
constexpr float kStepTolerance = 1e-6f;  // the last Newton step, relative to lambda
// The quartic's slope at lambda (the product of lambda's gaps to the other three
// eigenvalues, with |C|_F = 1) below which the float solution is not trusted. With
// det C < 0 the root is found less accurately (its terms cancel), so the bar is higher.
constexpr float kSlopeTolerance = 1e-2f;
constexpr float kReflectedSlopeTolerance = 1e-1f;

/// Horn's symmetric matrix N for S = C^T (rotation taking p to q), 10 unique entries:
/// n[0]=N00 n[1]=N01 n[2]=N02 n[3]=N03 n[4]=N11 n[5]=N12 n[6]=N13 n[7]=N22 n[8]=N23 n[9]=N33.
inline void hornMatrix(const float c[9], float n[10]) {
  // S_ab = sum p_a q_b = C_ba, C row-major C[r*3+c] = sum q_r p_c.
  const float sxx = c[0], sxy = c[3], sxz = c[6];
  const float syx = c[1], syy = c[4], syz = c[7];
  const float szx = c[2], szy = c[5], szz = c[8];
  n[0] = sxx + syy + szz;
  n[1] = syz - szy;
  n[2] = szx - sxz;
  n[3] = sxy - syx;
  n[4] = sxx - syy - szz;
  n[5] = sxy + syx;
  n[6] = szx + sxz;
  n[7] = -sxx + syy - szz;
  n[8] = syz + szy;
  n[9] = -sxx - syy + szz;
}

/// Rotation matrix (row-major) of the unit quaternion (w, x, y, z).
inline void quaternionToMatrix(float w, float x, float y, float z, float r[9]) {
  r[0] = 1 - 2 * (y * y + z * z);
  r[1] = 2 * (x * y - w * z);
  r[2] = 2 * (x * z + w * y);
  r[3] = 2 * (x * y + w * z);
  r[4] = 1 - 2 * (x * x + z * z);
  r[5] = 2 * (y * z - w * x);
  r[6] = 2 * (x * z - w * y);
  r[7] = 2 * (y * z + w * x);
  r[8] = 1 - 2 * (x * x + y * y);
}

/// Exact fallback for one vertex: the top eigenvector of N by a 4x4 eigensolver.
inline void exactRotation(const float c[9], float r[9]) {
  float n[10];
  hornMatrix(c, n);
  Eigen::Matrix4d m;
  m << n[0], n[1], n[2], n[3], n[1], n[4], n[5], n[6], n[2], n[5], n[7], n[8], n[3], n[6], n[8], n[9];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(m);
  const Eigen::Vector4d q = solver.eigenvectors().col(3);
  quaternionToMatrix(float(q[0]), float(q[1]), float(q[2]), float(q[3]), r);
}

/// a b - c d to within about one rounding of the result (Kahan's algorithm with FMA):
/// the cofactors of a nearly singular C keep their relative accuracy.
inline float det2(float a, float b, float c, float d) {
  const float w = c * d;
  return std::fma(a, b, -w) + std::fma(-c, d, w);
}

/// For `count` vertices, C given as 9 arrays (C[e][k], e = row*3+col), writes R as
/// 9 arrays. Lanes with C == 0 (or below the smallest normal float) get the identity.
template <int Block>
void fitRotations(const float (&C)[9][Block], float (&R)[9][Block], int count) {
  alignas(64) float unit[Block];  // 1 / |C|_F: everything below is for C / |C|_F
  alignas(64) float t[Block];     // |C|_F^2 (1 up to rounding)
  alignas(64) float i2[Block];    // |cof C|_F^2, the sum of the squared 2x2 minors
  alignas(64) float det[Block];   // det C
  alignas(64) float lambda[Block];
  alignas(64) float step[Block];   // the last Newton step
  alignas(64) float slope[Block];  // the quartic's slope at lambda; the fallback's test
  for (int k = 0; k < count; ++k) {
    const float c0 = C[0][k], c1 = C[1][k], c2 = C[2][k], c3 = C[3][k], c4 = C[4][k];
    const float c5 = C[5][k], c6 = C[6][k], c7 = C[7][k], c8 = C[8][k];
    // |C|_F outside float's range (above 1.8e19 or below 1e-19, not a mesh's scale) is
    // flagged through unit = -1 and solved exactly, rescaled, below.
    const float frob = c0 * c0 + c1 * c1 + c2 * c2 + c3 * c3 + c4 * c4 + c5 * c5 + c6 * c6 + c7 * c7 + c8 * c8;
    const bool normal = frob >= std::numeric_limits<float>::min() && frob <= std::numeric_limits<float>::max();
    const float scale = normal ? 1.0f / std::sqrt(frob) : 0.0f;
    const float size = std::fabs(c0) + std::fabs(c1) + std::fabs(c2) + std::fabs(c3) + std::fabs(c4) + std::fabs(c5) +
                       std::fabs(c6) + std::fabs(c7) + std::fabs(c8);
    unit[k] = normal ? scale : size > 0.0f ? -1.0f : 0.0f;
    const float a = c0 * scale, b = c1 * scale, c = c2 * scale, d = c3 * scale, e = c4 * scale;
    const float f = c5 * scale, g = c6 * scale, h = c7 * scale, i = c8 * scale;
    const float k0 = det2(e, i, f, h), k1 = det2(f, g, d, i), k2 = det2(d, h, e, g);
    const float k3 = det2(c, h, b, i), k4 = det2(a, i, c, g), k5 = det2(b, g, a, h);
    const float k6 = det2(b, f, c, e), k7 = det2(c, d, a, f), k8 = det2(a, e, b, d);
    const float tt = a * a + b * b + c * c + d * d + e * e + f * f + g * g + h * h + i * i;
    const float ii = k0 * k0 + k1 * k1 + k2 * k2 + k3 * k3 + k4 * k4 + k5 * k5 + k6 * k6 + k7 * k7 + k8 * k8;
    const float dd = a * k0 + b * k1 + c * k2;
    t[k] = tt, i2[k] = ii, det[k] = dd;
    // With singular values s1 >= s2 >= s3 and s3' = s3 sign(det C), N's eigenvalues are
    // s1+s2+s3', s1-s2-s3', -s1+s2-s3', -s1-s2+s3', and the largest, lambda, satisfies
    // lambda^2 = T + 2 e, e = s1 s2 + (s1 + s2) s3', e^2 = I2 + 2 det lambda. So e <= sqrt(3 I2)
    // (Cauchy-Schwarz), and with det < 0 also e^2 <= I2 + 2 det sqrt(T / 3) (lambda >= s1).
    // The bound is as tight for nearly collinear handles as for any others.
    const float reflected = ii + 2.0f * dd * std::sqrt(tt * (1.0f / 3.0f));
    const float bound = dd < 0.0f && reflected < 3.0f * ii ? reflected : 3.0f * ii;
    lambda[k] = std::sqrt(tt + 2.0f * std::sqrt(bound > 0.0f ? bound : 0.0f));
  }
  // Newton on the quartic det(lambda I - N) = (lambda^2 - T)^2 - 4 I2 - 8 det lambda, from
  // above: beyond its largest root the quartic is increasing and convex, so every step
  // stays above the root and moves toward it.
  auto newton = [&](int steps) {
    for (int s = 0; s < steps; ++s) {
      for (int k = 0; k < count; ++k) {
        const float l = lambda[k], u = l * l - t[k];
        const float p = u * u - 4.0f * i2[k] - 8.0f * det[k] * l;
        const float dp = 4.0f * l * u - 8.0f * det[k];
        const float d = dp > 0.0f && p > 0.0f ? p / dp : 0.0f;
        lambda[k] = l - d;
        step[k] = d;
        slope[k] = dp;
      }
    }
  };
  auto converged = [&] {
    int open = 0;
    for (int k = 0; k < count; ++k) open |= step[k] > kStepTolerance * lambda[k];
    return open == 0;
  };
  newton(kNewtonSteps);
  for (int s = 0; s < kExtraNewtonSteps && !converged(); s += 2) newton(2);
  for (int k = 0; k < count; ++k) {
    const float s = unit[k] > 0.0f ? unit[k] : 0.0f;
    const float c[9] = {C[0][k] * s, C[1][k] * s, C[2][k] * s, C[3][k] * s, C[4][k] * s,
                        C[5][k] * s, C[6][k] * s, C[7][k] * s, C[8][k] * s};
    float n[10];
    hornMatrix(c, n);
    const float l = lambda[k];
    const float a00 = n[0] - l, a01 = n[1], a02 = n[2], a03 = n[3], a11 = n[4] - l, a12 = n[5], a13 = n[6];
    const float a22 = n[7] - l, a23 = n[8], a33 = n[9] - l;
    // The adjugate of the symmetric A = N - lambda I by Laplace expansion: the 2x2 minors
    // of rows 0-1 (s) and of rows 2-3 (m). Of rank one, -slope q q^T, where lambda is simple.
    const float s0 = a00 * a11 - a01 * a01, s1 = a00 * a12 - a01 * a02, s2 = a00 * a13 - a01 * a03;
    const float s3 = a01 * a12 - a11 * a02, s4 = a01 * a13 - a11 * a03, s5 = a02 * a13 - a12 * a03;
    const float m1 = a02 * a23 - a03 * a22, m2 = a02 * a33 - a03 * a23, m3 = a12 * a23 - a13 * a22;
    const float m4 = a12 * a33 - a13 * a23, m5 = a22 * a33 - a23 * a23;
    const float j00 = a11 * m5 - a12 * m4 + a13 * m3;
    const float j01 = -a01 * m5 + a02 * m4 - a03 * m3;
    const float j02 = a13 * s5 - a23 * s4 + a33 * s3;
    const float j03 = -a12 * s5 + a22 * s4 - a23 * s3;
    const float j11 = a00 * m5 - a02 * m2 + a03 * m1;
    const float j12 = -a03 * s5 + a23 * s2 - a33 * s1;
    const float j13 = a02 * s5 - a22 * s2 + a23 * s1;
    const float j22 = a03 * s4 - a13 * s2 + a33 * s0;
    const float j23 = -a02 * s4 + a12 * s2 - a23 * s0;
    const float j33 = a02 * s3 - a12 * s1 + a22 * s0;
    // The column with the largest diagonal entry (all four share a sign) is q times the
    // largest |q_j|: the best conditioned.
    const float d0 = std::fabs(j00), d1 = std::fabs(j11), d2 = std::fabs(j22), d3 = std::fabs(j33);
    float w = j00, x = j01, y = j02, z = j03, best = d0;
    if (d1 > best) {
      best = d1;
      w = j01;
      x = j11;
      y = j12;
      z = j13;
    }
    if (d2 > best) {
      best = d2;
      w = j02;
      x = j12;
      y = j22;
      z = j23;
    }
    if (d3 > best) {
      w = j03;
      x = j13;
      y = j23;
      z = j33;
    }
    const float norm2 = w * w + x * x + y * y + z * z;
    const float inv = norm2 > 0.0f ? 1.0f / std::sqrt(norm2) : 0.0f;
    w = norm2 > 0.0f ? w * inv : 1.0f;  // C == 0: the identity
    float r[9];
    quaternionToMatrix(w, x * inv, y * inv, z * inv, r);
    for (int e = 0; e < 9; ++e) R[e][k] = r[e];
  }
  alignas(64) int refit[Block];
  int any = 0;
  for (int k = 0; k < count; ++k) {
    const float bar = det[k] < 0.0f ? kReflectedSlopeTolerance : kSlopeTolerance;
    const bool solved = slope[k] >= bar && step[k] <= kStepTolerance * lambda[k];
    refit[k] = unit[k] != 0.0f && !solved;  // C == 0 keeps the identity
    any |= refit[k];
  }
  if (any == 0) return;
  for (int k = 0; k < count; ++k) {
    if (!refit[k]) continue;
    // The top two eigenvalues nearly tie, or C is beyond float's range: solve exactly,
    // scaled by the largest entry first.
    float big = 0.0f;
    for (int e = 0; e < 9; ++e) big = std::fmax(big, std::fabs(C[e][k]));
    float c[9], r[9];
    for (int e = 0; e < 9; ++e) c[e] = C[e][k] / big;
    exactRotation(c, r);
    for (int e = 0; e < 9; ++e) R[e][k] = r[e];
  }
}

}  // namespace posemls::kernels
