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

/// The progress of one stage of longer work, mapped into [from, to] of the whole.
inline ProgressCallback progressStage(const ProgressCallback& progress, double from, double to) {
  if (!progress) return {};
  return [=](double fraction) { return progress(from + (to - from) * fraction); };
}

/// Throws Cancelled when `progress` (if any) asks to stop at `fraction`.
inline void reportProgress(const ProgressCallback& progress, double fraction) {
  if (progress && !progress(fraction)) throw Cancelled();
}

}  // namespace posemls
