#pragma once
// The exact rigid fit of a block of vertices at once: the rotation R maximising
// tr(R^T C) for each vertex's 3x3 cross-covariance C. Horn's 4x4 quaternion matrix
// N(C) is shifted to be positive semi-definite and squared repeatedly (power
// iteration, 2^kSquarings steps), vectorised across the block. Lanes that did not
// converge (nearly collinear handles) are redone exactly with a 4x4 eigensolver.

#include <Eigen/Eigenvalues>
#include <cmath>

namespace posemls::kernels {

constexpr int kSquarings = 6;       // 64 power steps: enough unless the top two eigenvalues nearly tie
constexpr int kExtraSquarings = 4;  // then 1024 steps for a block where some vertex has not converged
constexpr float kResidualTolerance = 2e-6f;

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
  r[0] = 1 - 2 * (y * y + z * z); r[1] = 2 * (x * y - w * z);     r[2] = 2 * (x * z + w * y);
  r[3] = 2 * (x * y + w * z);     r[4] = 1 - 2 * (x * x + z * z); r[5] = 2 * (y * z - w * x);
  r[6] = 2 * (x * z - w * y);     r[7] = 2 * (y * z + w * x);     r[8] = 1 - 2 * (x * x + y * y);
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

/// For `count` vertices, C given as 9 arrays (C[e][k], e = row*3+col), writes R as
/// 9 arrays. Lanes with C == 0 get the identity.
template <int Block>
void fitRotations(const float (&C)[9][Block], float (&R)[9][Block], int count) {
  alignas(64) float n[10][Block];
  alignas(64) float residual[Block];
  for (int k = 0; k < count; ++k) {
    float c[9], m[10];
    for (int e = 0; e < 9; ++e) c[e] = C[e][k];
    hornMatrix(c, m);
    // Shift so the wanted (most positive) eigenvalue also has the largest magnitude. With
    // N's eigenvalues s1+s2+d s3, s1-s2-d s3, -s1+s2-d s3, -s1-s2+d s3 (d = sign det C), any
    // shift above s3 does, and |C|_F / sqrt(3) >= s3. A small shift converges fastest.
    float frob = 0.0f;
    for (int e = 0; e < 9; ++e) frob += c[e] * c[e];
    const float shift = 0.58f * std::sqrt(frob);
    m[0] += shift; m[4] += shift; m[7] += shift; m[9] += shift;
    const float inv = shift > 0.0f ? 1.0f / (4.0f * shift) : 0.0f;  // trace = 4 shift
    for (int e = 0; e < 10; ++e) n[e][k] = m[e] * inv;
  }
  auto square = [&](int times) {
    for (int s = 0; s < times; ++s) {
      for (int k = 0; k < count; ++k) {
        const float a = n[0][k], b = n[1][k], c = n[2][k], d = n[3][k], e = n[4][k];
        const float f = n[5][k], g = n[6][k], h = n[7][k], i = n[8][k], j = n[9][k];
        // Symmetric [[a b c d][b e f g][c f h i][d g i j]] squared, scaled to unit trace.
        const float m0 = a * a + b * b + c * c + d * d;
        const float m1 = a * b + b * e + c * f + d * g;
        const float m2 = a * c + b * f + c * h + d * i;
        const float m3 = a * d + b * g + c * i + d * j;
        const float m4 = b * b + e * e + f * f + g * g;
        const float m5 = b * c + e * f + f * h + g * i;
        const float m6 = b * d + e * g + f * i + g * j;
        const float m7 = c * c + f * f + h * h + i * i;
        const float m8 = c * d + f * g + h * i + i * j;
        const float m9 = d * d + g * g + i * i + j * j;
        const float trace = m0 + m4 + m7 + m9;
        const float inv = trace > 0.0f ? 1.0f / trace : 0.0f;
        n[0][k] = m0 * inv; n[1][k] = m1 * inv; n[2][k] = m2 * inv; n[3][k] = m3 * inv; n[4][k] = m4 * inv;
        n[5][k] = m5 * inv; n[6][k] = m6 * inv; n[7][k] = m7 * inv; n[8][k] = m8 * inv; n[9][k] = m9 * inv;
      }
    }
  };
  // A rank-one unit-trace matrix u u^T has column j of squared norm u_j^2 = its diagonal
  // entry: 1 - |column|^2 / diagonal measures what is left of the other eigenvectors.
  auto converged = [&] {
    bool all = true;
    for (int k = 0; k < count; ++k) {
      const float d0 = n[0][k], d1 = n[4][k], d2 = n[7][k], d3 = n[9][k];
      const bool c0 = d0 >= d1 && d0 >= d2 && d0 >= d3, c1 = !c0 && d1 >= d2 && d1 >= d3, c2 = !c0 && !c1 && d2 >= d3;
      const float x0 = c0 ? n[0][k] : c1 ? n[1][k] : c2 ? n[2][k] : n[3][k];
      const float x1 = c0 ? n[1][k] : c1 ? n[4][k] : c2 ? n[5][k] : n[6][k];
      const float x2 = c0 ? n[2][k] : c1 ? n[5][k] : c2 ? n[7][k] : n[8][k];
      const float x3 = c0 ? n[3][k] : c1 ? n[6][k] : c2 ? n[8][k] : n[9][k];
      const float best = c0 ? d0 : c1 ? d1 : c2 ? d2 : d3;
      const float norm2 = x0 * x0 + x1 * x1 + x2 * x2 + x3 * x3;
      residual[k] = best > 0.0f ? std::fabs(1.0f - norm2 / best) : 0.0f;
      all = all && residual[k] <= kResidualTolerance;
    }
    return all;
  };
  square(kSquarings);
  if (!converged()) {
    square(kExtraSquarings);
    converged();
  }
  for (int k = 0; k < count; ++k) {
    // N is now nearly rank one, q q^T: take the column with the largest diagonal.
    const float d0 = n[0][k], d1 = n[4][k], d2 = n[7][k], d3 = n[9][k];
    float w = n[0][k], x = n[1][k], y = n[2][k], z = n[3][k], best = d0;
    if (d1 > best) { best = d1; w = n[1][k]; x = n[4][k]; y = n[5][k]; z = n[6][k]; }
    if (d2 > best) { best = d2; w = n[2][k]; x = n[5][k]; y = n[7][k]; z = n[8][k]; }
    if (d3 > best) { best = d3; w = n[3][k]; x = n[6][k]; y = n[8][k]; z = n[9][k]; }
    const float norm2 = w * w + x * x + y * y + z * z;
    const float inv = norm2 > 0.0f ? 1.0f / std::sqrt(norm2) : 0.0f;
    w = norm2 > 0.0f ? w * inv : 1.0f;
    float r[9];
    quaternionToMatrix(w, x * inv, y * inv, z * inv, r);
    for (int e = 0; e < 9; ++e) R[e][k] = r[e];
  }
  for (int k = 0; k < count; ++k) {
    if (residual[k] > kResidualTolerance) {  // the top two eigenvalues nearly tie: solve exactly
      float c[9], r[9];
      for (int e = 0; e < 9; ++e) c[e] = C[e][k];
      exactRotation(c, r);
      for (int e = 0; e < 9; ++e) R[e][k] = r[e];
    }
  }
}

}  // namespace posemls::kernels
