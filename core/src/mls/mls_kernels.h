#pragma once
// The per-frame MLS evaluation of one block of vertices: accumulate the weighted sums
// over the handles (handle-major: each handle's weights are contiguous), then solve the
// per-vertex fit. Plain loops over the block that the compiler vectorises.
//
// Coordinates are taken relative to each rest vertex v (p_i - v, q_i - v), so nothing
// depends on the mesh's distance from the origin.

#include <cmath>
#include <limits>

#include "mls/fast_math.h"
#include "mls/rotation_fit.h"
#include "posemls/mls/deformer.h"

namespace posemls::kernels {

constexpr int kBlock = 64;

struct Block {
  alignas(64) float x[kBlock], y[kBlock], z[kBlock];  // rest positions
  alignas(64) float P[3][kBlock];    // p* - v
  alignas(64) float Q[3][kBlock];    // q* - v
  alignas(64) float C[9][kBlock];    // sum w q^ p^^T (+ frame terms), row-major
  alignas(64) float PP[6][kBlock];   // sum w p^ p^^T: xx xy xz yy yz zz (affine)
  alignas(64) float pp[kBlock];      // sum w |p^|^2 (similarity)
  alignas(64) float L[kBlock];       // sum w frameWeight l^2
  alignas(64) float W[kBlock];       // running sum of weights
  alignas(64) float M[9][kBlock];    // the fitted linear map
  alignas(64) float rv[4][kBlock];   // rigid-fast: weighted rotation vector sum and weight sum
};

// One handle's terms for the block, by West's weighted update: the running means move
// toward the handle's point and the covariance gains w W / W' (q - q*)(p - p*)^T with the
// means before the update. Every product is of differences at the scale of the handles'
// spread, so float32 keeps C accurate even where one handle holds nearly all the weight
// (the textbook sum w q p^T - q* p*^T loses it there). A point handle has no lambda and
// no frame term. Without `Covariance` (rigid-fast, which needs only the means) C and the
// frame terms are skipped.
template <bool Ellipsoid, bool Affine, bool Similarity, bool Covariance = true>
inline void accumulateHandle(Block& b, const detail::HandleFrame& f, std::size_t begin, int count) {
  const float* __restrict w = f.weights + begin;
  const float* __restrict lam = Ellipsoid ? f.lambdas + begin : nullptr;
  for (int k = 0; k < count; ++k) {
    const float l = Ellipsoid ? lam[k] : 0.0f;
    const float wk = w[k];
    const float before = b.W[k], after = before + wk;
    b.W[k] = after;
    const float share = after > 0.0f ? wk / after : 0.0f;  // how far the means move
    const float gain = before * share;                     // w W / W'
    const float dpx = f.head[0] - b.x[k] + l * f.axis[0] - b.P[0][k];
    const float dpy = f.head[1] - b.y[k] + l * f.axis[1] - b.P[1][k];
    const float dpz = f.head[2] - b.z[k] + l * f.axis[2] - b.P[2][k];
    const float dqx = f.posedHead[0] - b.x[k] + l * f.posedAxis[0] - b.Q[0][k];
    const float dqy = f.posedHead[1] - b.y[k] + l * f.posedAxis[1] - b.Q[1][k];
    const float dqz = f.posedHead[2] - b.z[k] + l * f.posedAxis[2] - b.Q[2][k];
    b.P[0][k] += share * dpx; b.P[1][k] += share * dpy; b.P[2][k] += share * dpz;
    b.Q[0][k] += share * dqx; b.Q[1][k] += share * dqy; b.Q[2][k] += share * dqz;
    if constexpr (!Covariance) continue;
    const float gx = gain * dqx, gy = gain * dqy, gz = gain * dqz;
    b.C[0][k] += gx * dpx; b.C[1][k] += gx * dpy; b.C[2][k] += gx * dpz;
    b.C[3][k] += gy * dpx; b.C[4][k] += gy * dpy; b.C[5][k] += gy * dpz;
    b.C[6][k] += gz * dpx; b.C[7][k] += gz * dpy; b.C[8][k] += gz * dpz;
    if constexpr (Ellipsoid) {
      for (int e = 0; e < 9; ++e) b.C[e][k] += wk * f.frame[e];
      b.L[k] += wk * f.frameScale;
    }
    if constexpr (Similarity) b.pp[k] += gain * (dpx * dpx + dpy * dpy + dpz * dpz);
    if constexpr (Affine) {
      const float gpx = gain * dpx, gpy = gain * dpy;
      b.PP[0][k] += gpx * dpx; b.PP[1][k] += gpx * dpy; b.PP[2][k] += gpx * dpz;
      b.PP[3][k] += gpy * dpy; b.PP[4][k] += gpy * dpz; b.PP[5][k] += gain * dpz * dpz;
    }
  }
}

/// Weighted means p* - v, q* - v and (with `Covariance`) the centred sums of the block
/// (weights sum to one).
template <bool Affine, bool Similarity, bool Covariance = true>
inline void accumulate(Block& b, const detail::HandleFrame* frames, int handleCount, std::size_t begin, int count) {
  for (int e = 0; e < 3; ++e)
    for (int k = 0; k < count; ++k) b.P[e][k] = b.Q[e][k] = 0.0f;
  if constexpr (Covariance)
    for (int e = 0; e < 9; ++e)
      for (int k = 0; k < count; ++k) b.C[e][k] = 0.0f;
  for (int k = 0; k < count; ++k) b.pp[k] = b.L[k] = b.W[k] = 0.0f;
  if constexpr (Affine)
    for (int e = 0; e < 6; ++e)
      for (int k = 0; k < count; ++k) b.PP[e][k] = 0.0f;
  for (int h = 0; h < handleCount; ++h) {
    if (frames[h].lambdas)
      accumulateHandle<true, Affine, Similarity, Covariance>(b, frames[h], begin, count);
    else
      accumulateHandle<false, Affine, Similarity, Covariance>(b, frames[h], begin, count);
  }
}

/// Rigid-fast's second pass: the weighted mean of rotation vectors (paper Eq. 6, 12).
inline void rotationVectorMean(Block& b, const detail::HandleFrame* frames, int handleCount, std::size_t begin, int count) {
  for (int e = 0; e < 4; ++e)
    for (int k = 0; k < count; ++k) b.rv[e][k] = 0.0f;
  for (int h = 0; h < handleCount; ++h) {
    const detail::HandleFrame& f = frames[h];
    const float* __restrict w = f.weights + begin;
    if (f.lambdas) {  // an ellipsoid: its own rotation, weighted w * frameWeight * l^2
      for (int k = 0; k < count; ++k) {
        const float wt = w[k] * f.frameScale;
        b.rv[0][k] += wt * f.logRotation[0]; b.rv[1][k] += wt * f.logRotation[1]; b.rv[2][k] += wt * f.logRotation[2];
        b.rv[3][k] += wt;
      }
      continue;
    }
    for (int k = 0; k < count; ++k) {
      // p^ = p - p*, q^ = q - q* (both relative to v, so v cancels).
      const float px = f.head[0] - b.x[k] - b.P[0][k], py = f.head[1] - b.y[k] - b.P[1][k], pz = f.head[2] - b.z[k] - b.P[2][k];
      const float qx = f.posedHead[0] - b.x[k] - b.Q[0][k], qy = f.posedHead[1] - b.y[k] - b.Q[1][k], qz = f.posedHead[2] - b.z[k] - b.Q[2][k];
      const float cx = py * qz - pz * qy, cy = pz * qx - px * qz, cz = px * qy - py * qx;
      const float sine = std::sqrt(cx * cx + cy * cy + cz * cz);  // |p^||q^| sin(theta)
      const float cosine = px * qx + py * qy + pz * qz;          // |p^||q^| cos(theta)
      const float theta = fastmath::atan2Positive(sine, cosine);
      const float lengths = std::sqrt((px * px + py * py + pz * pz) * (qx * qx + qy * qy + qz * qz));
      // w~ r_i = w |p^||q^| theta n_i = w |p^||q^| theta (p^ x q^) / |p^ x q^|
      const float scale = sine > 1e-30f ? w[k] * lengths * theta / sine : w[k];
      b.rv[0][k] += scale * cx; b.rv[1][k] += scale * cy; b.rv[2][k] += scale * cz;
      b.rv[3][k] += w[k] * lengths;
    }
  }
  for (int k = 0; k < count; ++k) {
    // A total weight below the smallest normal float (far handles at a high alpha) has no
    // finite inverse: the rotation is then the identity rather than NaN.
    const float inv = b.rv[3][k] >= std::numeric_limits<float>::min() ? 1.0f / b.rv[3][k] : 0.0f;
    const float rx = b.rv[0][k] * inv, ry = b.rv[1][k] * inv, rz = b.rv[2][k] * inv;
    // Rodrigues: R = I + sin(t)/t [r]x + (1 - cos(t))/t^2 [r]x^2.
    const float t2 = rx * rx + ry * ry + rz * rz, t = std::sqrt(t2);
    // |r| <= pi up to rounding (a weighted mean of angles in [0, pi]), so one conditional
    // subtraction keeps sinCos in [0, 2 pi); std::fmod, a library call, kept the loop
    // from vectorising (rigid-fast 43 -> ms at 3M x 5).
    constexpr float twoPi = 6.28318530718f;
    float sine, cosine;
    fastmath::sinCos(t >= twoPi ? t - twoPi : t, sine, cosine);
    const float s = t > 1e-8f ? sine / t : 1.0f;
    const float c = t > 1e-8f ? (1.0f - cosine) / t2 : 0.5f;
    b.M[0][k] = 1 - c * (ry * ry + rz * rz); b.M[1][k] = -s * rz + c * rx * ry; b.M[2][k] = s * ry + c * rx * rz;
    b.M[3][k] = s * rz + c * rx * ry; b.M[4][k] = 1 - c * (rx * rx + rz * rz); b.M[5][k] = -s * rx + c * ry * rz;
    b.M[6][k] = -s * ry + c * rx * rz; b.M[7][k] = s * rx + c * ry * rz; b.M[8][k] = 1 - c * (rx * rx + ry * ry);
  }
}

/// Similarity: M = s R with s = tr(R^T C) / (sum w |p^|^2 + 3 sum w l^2); R already in M.
inline void scaleRotations(Block& b, int count) {
  for (int k = 0; k < count; ++k) {
    float num = 0.0f;
    for (int e = 0; e < 9; ++e) num += b.M[e][k] * b.C[e][k];
    const float den = b.pp[k] + 3.0f * b.L[k];
    const float s = den > 1e-30f && num > 0.0f ? num / den : 1.0f;
    for (int e = 0; e < 9; ++e) b.M[e][k] *= s;
  }
}

/// Affine: M = C (sum w p^ p^^T + sum w l^2 I)^-1 where well-conditioned; elsewhere keeps
/// the similarity already in M (METHOD.md's fallback). Returns nothing: M is updated.
inline void affineFits(Block& b, int count) {
  for (int k = 0; k < count; ++k) {
    const float l = b.L[k];
    float a = b.PP[0][k] + l, bb = b.PP[1][k], c = b.PP[2][k];
    float d = b.PP[3][k] + l, e = b.PP[4][k], f = b.PP[5][k] + l;
    // Work on the covariance scaled to unit trace, so the test below is scale-free.
    const float trace = a + d + f;
    if (!(trace > 1e-20f)) continue;  // all weight on one handle: nothing to fit
    const float unit = 1.0f / trace;
    a *= unit, bb *= unit, c *= unit, d *= unit, e *= unit, f *= unit;
    // Inverse of the symmetric [[a b c][b d e][c e f]] by cofactors.
    const float i00 = d * f - e * e, i01 = c * e - bb * f, i02 = bb * e - c * d;
    const float i11 = a * f - c * c, i12 = bb * c - a * e, i22 = a * d - bb * bb;
    const float det = a * i00 + bb * i01 + c * i02;
    // Ill-conditioned (handles nearly coplanar as seen from v): keep the similarity.
    if (!(det > 1e-6f)) continue;
    const float inv = unit / det;
    const float m[9] = {i00 * inv, i01 * inv, i02 * inv, i01 * inv, i11 * inv, i12 * inv, i02 * inv, i12 * inv, i22 * inv};
    for (int r = 0; r < 3; ++r) {
      const float c0 = b.C[r * 3][k], c1 = b.C[r * 3 + 1][k], c2 = b.C[r * 3 + 2][k];
      b.M[r * 3 + 0][k] = c0 * m[0] + c1 * m[3] + c2 * m[6];
      b.M[r * 3 + 1][k] = c0 * m[1] + c1 * m[4] + c2 * m[7];
      b.M[r * 3 + 2][k] = c0 * m[2] + c1 * m[5] + c2 * m[8];
    }
  }
}

/// v' = M (v - p*) + q* = v + (q* - v) - M (p* - v), written as xyz triples.
inline void writePositions(const Block& b, float* out, int count) {
  for (int k = 0; k < count; ++k) {
    const float px = b.P[0][k], py = b.P[1][k], pz = b.P[2][k];
    out[3 * k + 0] = b.x[k] + b.Q[0][k] - (b.M[0][k] * px + b.M[1][k] * py + b.M[2][k] * pz);
    out[3 * k + 1] = b.y[k] + b.Q[1][k] - (b.M[3][k] * px + b.M[4][k] * py + b.M[5][k] * pz);
    out[3 * k + 2] = b.z[k] + b.Q[2][k] - (b.M[6][k] * px + b.M[7][k] * py + b.M[8][k] * pz);
  }
}

}  // namespace posemls::kernels
