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
  float r = t * (0.99997726f + t2 * (-0.33262347f + t2 * (0.19354346f + t2 * (-0.11643287f + t2 * (0.05265332f + t2 * -0.01172120f)))));
  r = y > ax ? 1.57079632679f - r : r;
  return x < 0.0f ? 3.14159265359f - r : r;
}

}  // namespace posemls::fastmath
