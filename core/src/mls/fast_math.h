#pragma once
// Branch-free scalar maths that the compiler vectorises across vertices.

#include <algorithm>
#include <cmath>

namespace posemls::fastmath {

/// atan2(y, x) for y >= 0, max error about 1e-5 rad (a degree-11 odd minimax polynomial).
inline float atan2Positive(float y, float x) {
  const float ax = std::fabs(x);
  const float hi = std::max(ax, y), lo = std::min(ax, y);
  const float t = hi > 0.0f ? lo / hi : 0.0f;
  const float t2 = t * t;
  float r =
      t * (0.99997726f + t2 * (-0.33262347f + t2 * (0.19354346f + t2 * (-0.11643287f + t2 * (0.05265332f + t2 * -0.01172120f)))));
  r = y > ax ? 1.57079632679f - r : r;
  return x < 0.0f ? 3.14159265359f - r : r;
}

/// sin(t) and cos(t) for t in [0, 2 pi) to about 1e-7 (Taylor polynomials on [0, pi/2]
/// after folding by symmetry); a rotation angle never leaves that range here.
inline void sinCos(float t, float& sine, float& cosine) {
  constexpr float pi = 3.14159265359f, halfPi = 1.57079632679f;
  const bool lower = t > pi;  // sin(t) = -sin(t - pi), cos(t) = -cos(t - pi)
  float a = lower ? t - pi : t;
  const bool second = a > halfPi;  // sin(a) = sin(pi - a), cos(a) = -cos(pi - a)
  a = second ? pi - a : a;
  const float a2 = a * a;
  float s =
      a * (1.0f + a2 * (-1.0f / 6 + a2 * (1.0f / 120 + a2 * (-1.0f / 5040 + a2 * (1.0f / 362880 + a2 * (-1.0f / 39916800))))));
  float c = 1.0f +
            a2 * (-0.5f +
                  a2 * (1.0f / 24 + a2 * (-1.0f / 720 + a2 * (1.0f / 40320 + a2 * (-1.0f / 3628800 + a2 * (1.0f / 479001600))))));
  c = second ? -c : c;
  sine = lower ? -s : s;
  cosine = lower ? -c : c;
}

}  // namespace posemls::fastmath
