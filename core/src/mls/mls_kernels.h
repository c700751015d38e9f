#pragma once
// The per-frame MLS evaluation of one block of vertices: accumulate the weighted sums
// over the handles (handle-major: each handle's weights are contiguous), then solve the
// per-vertex fit. Plain loops over the block that the compiler vectorises.
//
// Coordinates are taken relative to each rest vertex v (p_i - v, q_i - v), so nothing
// depends on the mesh's distance from the origin.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "mls/fast_math.h"
#include "mls/rotation_fit.h"
#include "posemls/mls/deformer.h"

namespace posemls::kernels {

constexpr int kBlock = 64;

struct Block {
  alignas(64) float x[kBlock], y[kBlock], z[kBlock];  // rest positions
  alignas(64) float P[3][kBlock];                     // p* - v
  alignas(64) float Q[3][kBlock];                     // q* - v
  alignas(64) float C[9][kBlock];                     // sum w q^ p^^T (+ frame terms), row-major
  alignas(64) float PP[6][kBlock];                    // sum w p^ p^^T: xx xy xz yy yz zz (affine)
  alignas(64) float pp[kBlock];                       // sum w |p^|^2 (similarity)
  alignas(64) float L[kBlock];                        // sum w frameWeight l^2
  alignas(64) float M[9][kBlock];                     // the fitted linear map
  alignas(64) float rv[4][kBlock];                    // rigid-fast: weighted rotation vector sum and weight sum
};

// A group of vertices in one SIMD register (GCC/clang vector extensions): the sums over
// the handles stay in registers while the handles are walked, and reach the block's
// arrays once per group rather than once per handle (the loads and stores of those
// arrays, not the arithmetic, bounded the one-handle-at-a-time loop).
// One register wide: wider groups would spill (AVX2 has 16 registers) or, without AVX,
// change how vectors are passed.
#if defined(__AVX512F__)
constexpr int kLanes = 16;
#elif defined(__AVX__)
constexpr int kLanes = 8;
#else
constexpr int kLanes = 4;
#endif
static_assert(kBlock % kLanes == 0);
using Lanes = float __attribute__((vector_size(kLanes * sizeof(float))));

inline Lanes loadLanes(const float* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
/// The first `count` (< kLanes) floats at `p`, zeros after: nothing past an array's end is read.
inline Lanes loadLanes(const float* p, int count) {
  Lanes v = {};
  std::memcpy(&v, p, sizeof(float) * std::size_t(count));
  return v;
}
inline void storeLanes(float* p, Lanes v) { std::memcpy(p, &v, sizeof v); }

/// One lane group's running sums over the handles.
struct LaneSums {
  Lanes W = {}, P[3] = {}, Q[3] = {}, C[9] = {}, L = {}, pp = {}, PP[6] = {};
};

// One handle's terms, by West's weighted update: the running means move toward the
// handle's point and the covariance gains w W / W' (q - q*)(p - p*)^T with the means
// before the update. Every product is of differences at the scale of the handles'
// spread, so float32 keeps C accurate even where one handle holds nearly all the weight
// (the textbook sum w q p^T - q* p*^T loses it there). A point handle has no lambda and
// no frame term. Without `Covariance` (rigid-fast, which needs only the means) C and the
// frame terms are skipped. x, y, z are the rest positions.
template <bool Ellipsoid, bool Affine, bool Similarity, bool Covariance>
inline void addHandle(LaneSums& s, const detail::HandleFrame& f, Lanes x, Lanes y, Lanes z, Lanes w, Lanes l,
                      const Lanes* keep = nullptr) {
  const Lanes zero = {}, one = zero + 1.0f;
  const Lanes before = s.W, after = before + w;
  s.W = after;
  const Lanes share = after > zero ? w / (after > zero ? after : one) : zero;  // how far the means move
  const Lanes gain = before * share;                                           // w W / W'
  // The point pair relative to v: p - v and q - v.
  Lanes px = f.head[0] - x + l * f.axis[0], py = f.head[1] - y + l * f.axis[1], pz = f.head[2] - z + l * f.axis[2];
  Lanes qx = f.posedHead[0] - x + l * f.posedAxis[0], qy = f.posedHead[1] - y + l * f.posedAxis[1];
  Lanes qz = f.posedHead[2] - z + l * f.posedAxis[2];
  if constexpr (Ellipsoid) {
    if (keep) {
      // Off the segment toward v (WeightOptions::reach): p - v = keep (e - v), and the
      // offset o = p - e = (keep - 1)(e - v) moves with the bone, q = e' + A o.
      const Lanes k = *keep - 1.0f;
      const Lanes ox = k * px, oy = k * py, oz = k * pz;
      px *= *keep, py *= *keep, pz *= *keep;
      qx += f.linear[0] * ox + f.linear[1] * oy + f.linear[2] * oz;
      qy += f.linear[3] * ox + f.linear[4] * oy + f.linear[5] * oz;
      qz += f.linear[6] * ox + f.linear[7] * oy + f.linear[8] * oz;
    }
  }
  const Lanes dpx = px - s.P[0], dpy = py - s.P[1], dpz = pz - s.P[2];
  const Lanes dqx = qx - s.Q[0], dqy = qy - s.Q[1], dqz = qz - s.Q[2];
  s.P[0] += share * dpx;
  s.P[1] += share * dpy;
  s.P[2] += share * dpz;
  s.Q[0] += share * dqx;
  s.Q[1] += share * dqy;
  s.Q[2] += share * dqz;
  if constexpr (!Covariance) return;
  const Lanes gx = gain * dqx, gy = gain * dqy, gz = gain * dqz;
  s.C[0] += gx * dpx;
  s.C[1] += gx * dpy;
  s.C[2] += gx * dpz;
  s.C[3] += gy * dpx;
  s.C[4] += gy * dpy;
  s.C[5] += gy * dpz;
  s.C[6] += gz * dpx;
  s.C[7] += gz * dpy;
  s.C[8] += gz * dpz;
  if constexpr (Ellipsoid) {
    for (int e = 0; e < 9; ++e) s.C[e] += w * f.frame[e];
    if constexpr (Similarity || Affine) s.L += w * f.frameScale;  // the rigid fit needs no L
  }
  if constexpr (Similarity) s.pp += gain * (dpx * dpx + dpy * dpy + dpz * dpz);
  if constexpr (Affine) {
    const Lanes gpx = gain * dpx, gpy = gain * dpy;
    s.PP[0] += gpx * dpx;
    s.PP[1] += gpx * dpy;
    s.PP[2] += gpx * dpz;
    s.PP[3] += gpy * dpy;
    s.PP[4] += gpy * dpz;
    s.PP[5] += gain * dpz * dpz;
  }
}

/// Weighted means p* - v, q* - v and (with `Covariance`) the centred sums of the block
/// (weights sum to one). Lanes past `count` hold zero weights and are not written out.
/// `Reach`: some handle has point pairs off its segment (HandleFrame::keeps); without,
/// the loop is the one before the reach (a test per handle cost 4-6% a frame).
template <bool Affine, bool Similarity, bool Covariance = true, bool Reach = false>
inline void accumulate(Block& b, const detail::HandleFrame* frames, int handleCount, std::size_t begin, int count,
                       std::size_t vertexCount) {
  // A group reads one cache line of every handle's weights (and lambdas) in turn: with
  // many handles that is more streams than the hardware prefetcher follows, so the next
  // block's lines are requested here (700k vertices x 15 bones: 10.6-12.1 -> 6.7-7.0 ms).
  constexpr int kLineFloats = 16;
  for (std::size_t at = begin + kBlock; at < std::min(begin + 2 * kBlock, vertexCount); at += kLineFloats) {
    for (int h = 0; h < handleCount; ++h) {
      __builtin_prefetch(frames[h].weights + at);
      if (frames[h].lambdas) __builtin_prefetch(frames[h].lambdas + at);
      if (Reach && frames[h].keeps) __builtin_prefetch(frames[h].keeps + at);
    }
  }
  for (int first = 0; first < count; first += kLanes) {
    const int lanes = std::min(kLanes, count - first);
    const Lanes x = loadLanes(b.x + first), y = loadLanes(b.y + first), z = loadLanes(b.z + first);
    LaneSums s;
    for (int h = 0; h < handleCount; ++h) {
      const detail::HandleFrame& f = frames[h];
      const std::size_t at = begin + std::size_t(first);
      const Lanes w = lanes == kLanes ? loadLanes(f.weights + at) : loadLanes(f.weights + at, lanes);
      if (f.lambdas) {
        const Lanes l = lanes == kLanes ? loadLanes(f.lambdas + at) : loadLanes(f.lambdas + at, lanes);
        if (Reach && f.keeps) {
          const Lanes keep = lanes == kLanes ? loadLanes(f.keeps + at) : loadLanes(f.keeps + at, lanes);
          addHandle<true, Affine, Similarity, Covariance>(s, f, x, y, z, w, l, &keep);
        } else {
          addHandle<true, Affine, Similarity, Covariance>(s, f, x, y, z, w, l);
        }
      } else {
        addHandle<false, Affine, Similarity, Covariance>(s, f, x, y, z, w, Lanes{});
      }
    }
    for (int e = 0; e < 3; ++e) storeLanes(b.P[e] + first, s.P[e]), storeLanes(b.Q[e] + first, s.Q[e]);
    if constexpr (Covariance) {
      for (int e = 0; e < 9; ++e) storeLanes(b.C[e] + first, s.C[e]);
      if constexpr (Similarity || Affine) storeLanes(b.L + first, s.L);
    }
    if constexpr (Similarity) storeLanes(b.pp + first, s.pp);
    if constexpr (Affine)
      for (int e = 0; e < 6; ++e) storeLanes(b.PP[e] + first, s.PP[e]);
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
        b.rv[0][k] += wt * f.logRotation[0];
        b.rv[1][k] += wt * f.logRotation[1];
        b.rv[2][k] += wt * f.logRotation[2];
        b.rv[3][k] += wt;
      }
      continue;
    }
    for (int k = 0; k < count; ++k) {
      // p^ = p - p*, q^ = q - q* (both relative to v, so v cancels).
      const float px = f.head[0] - b.x[k] - b.P[0][k], py = f.head[1] - b.y[k] - b.P[1][k], pz = f.head[2] - b.z[k] - b.P[2][k];
      const float qx = f.posedHead[0] - b.x[k] - b.Q[0][k], qy = f.posedHead[1] - b.y[k] - b.Q[1][k],
                  qz = f.posedHead[2] - b.z[k] - b.Q[2][k];
      const float cx = py * qz - pz * qy, cy = pz * qx - px * qz, cz = px * qy - py * qx;
      const float sine = std::sqrt(cx * cx + cy * cy + cz * cz);  // |p^||q^| sin(theta)
      const float cosine = px * qx + py * qy + pz * qz;           // |p^||q^| cos(theta)
      const float theta = fastmath::atan2Positive(sine, cosine);
      const float lengths = std::sqrt((px * px + py * py + pz * pz) * (qx * qx + qy * qy + qz * qz));
      // w~ r_i = w |p^||q^| theta n_i = w |p^||q^| theta (p^ x q^) / |p^ x q^|
      const float scale = sine > 1e-30f ? w[k] * lengths * theta / sine : w[k];
      b.rv[0][k] += scale * cx;
      b.rv[1][k] += scale * cy;
      b.rv[2][k] += scale * cz;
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
    // from vectorising (rigid-fast at 3M x 5: 45-47 -> 19-24 ms).
    constexpr float twoPi = 6.28318530718f;
    float sine, cosine;
    fastmath::sinCos(t >= twoPi ? t - twoPi : t, sine, cosine);
    const float s = t > 1e-8f ? sine / t : 1.0f;
    const float c = t > 1e-8f ? (1.0f - cosine) / t2 : 0.5f;
    b.M[0][k] = 1 - c * (ry * ry + rz * rz);
    b.M[1][k] = -s * rz + c * rx * ry;
    b.M[2][k] = s * ry + c * rx * rz;
    b.M[3][k] = s * rz + c * rx * ry;
    b.M[4][k] = 1 - c * (rx * rx + rz * rz);
    b.M[5][k] = -s * rx + c * ry * rz;
    b.M[6][k] = -s * ry + c * rx * rz;
    b.M[7][k] = s * rx + c * ry * rz;
    b.M[8][k] = 1 - c * (rx * rx + ry * ry);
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
    // Ill-conditioned (handles nearly coplanar as seen from v): keep the similarity. Below
    // 1e-4 float32 rounding in the cofactors shows: with the surface falloff's sharp weights
    // a rest pose came back 3.5-8e-5 of the diagonal off at 1e-6 (METHOD.md wants 1e-5).
    if (!(det > 1e-4f)) continue;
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

/// The largest coordinate a result may have: beyond it a mesh's lengths (its diagonal, an
/// edge) overflow a float, so the file written would read back with an infinite size.
inline constexpr float kMaxResultCoordinate = 1e18f;

/// The first of `count` written xyz triples with a coordinate that is NaN, infinite or
/// beyond kMaxResultCoordinate, or `count`. Checked while the block is in cache: a separate
/// pass over a 3M-vertex result cost 5-7 % of the frame. (|x| <= limit is false for NaN.)
inline int firstNonFinite(const float* xyz, int count) {
  int usable = 1;
  for (int k = 0; k < 3 * count; ++k) usable &= std::fabs(xyz[k]) <= kMaxResultCoordinate;
  if (usable) return count;
  const auto bad = [](float x) { return !(std::fabs(x) <= kMaxResultCoordinate); };
  for (int k = 0; k < count; ++k)
    if (bad(xyz[3 * k]) || bad(xyz[3 * k + 1]) || bad(xyz[3 * k + 2])) return k;
  return count;
}

}  // namespace posemls::kernels
