#include "posemls/mls/handle.h"

#include <algorithm>
#include <cmath>

#include "posemls/base/errors.h"

namespace posemls {

bool sameWeightInputs(std::span<const Handle> a, std::span<const Handle> b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const Handle& x, const Handle& y) { return x.sameWeightsAs(y); });
}

void validateHandle(const Handle& h, const std::string& label) {
  if (!h.head.allFinite() || !h.tail.allFinite()) throw RigError(label + ": position is not finite (NaN or Inf)");
  if (!std::isfinite(h.radius)) throw RigError(label + ": radius is not finite");
  if (h.radius <= 0.0f) throw RigError(label + ": radius must be positive, got " + std::to_string(h.radius));
  if (!std::isfinite(h.influence) || h.influence <= 0.0f) throw RigError(label + ": weight size must be a positive number");
  if (h.alpha && (!std::isfinite(*h.alpha) || *h.alpha < 0.0f)) throw RigError(label + ": weight alpha must be a number >= 0");
  if (h.type == HandleType::Point && h.head != h.tail) throw RigError(label + ": a point handle has one position");
}

}  // namespace posemls
