#pragma once
// Progress reporting and cancellation for long work (weights, baking, export).

#include <functional>

#include "posemls/base/errors.h"

namespace posemls {

/// Called with the fraction done in [0, 1]; returns false to cancel the work.
/// It may be called from worker threads, but never from two at once.
using ProgressCallback = std::function<bool(double fraction)>;

/// Thrown by long work when its ProgressCallback asked to stop.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace posemls
