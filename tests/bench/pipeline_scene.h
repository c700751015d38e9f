#pragma once
// The pipeline benchmark's scenes: meshes subdivided by the benchmark itself (1-to-4
// midpoint subdivision, shared edges split once), the event-loop stall meter and the
// process's resident memory.

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <cstddef>

#include "posemls/mesh/mesh.h"

namespace posemls::bench {

/// Every triangle split into four at its edges' midpoints, `times` times (a closed mesh
/// stays closed; the shape is unchanged, so a rig fitted to `mesh` fits the result).
Mesh subdivide(Mesh mesh, int times);

/// Resident and peak resident memory of this process in MiB (from /proc/self/status; 0 if unknown).
double residentMiB();
double peakResidentMiB();

/// Measures the longest time the GUI thread's event loop went without running a 1 ms
/// timer while it is alive: the longest freeze a user would feel.
class StallMeter : public QObject {
 public:
  StallMeter();
  /// Forgets what was measured so far.
  void reset();
  /// The longest gap in milliseconds since the last reset, the running gap included.
  double longestMs() const;

 private:
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 lastTick_ = 0;
  qint64 longest_ = 0;
};

}  // namespace posemls::bench
