#include "pipeline_scene.h"

#include <fstream>
#include <string>
#include <unordered_map>

namespace posemls::bench {

Mesh subdivide(Mesh mesh, int times) {
  for (int pass = 0; pass < times; ++pass) {
    std::unordered_map<std::uint64_t, std::uint32_t> midpoints;
    midpoints.reserve(mesh.triangles.size() * 2);
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto [it, inserted] = midpoints.try_emplace(key, std::uint32_t(mesh.positions.size()));
      if (inserted) mesh.positions.push_back(0.5f * (mesh.positions[a] + mesh.positions[b]));
      return it->second;
    };
    std::vector<Triangle> next;
    next.reserve(4 * mesh.triangles.size());
    for (const Triangle& t : mesh.triangles) {
      const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({ab, t[1], bc});
      next.push_back({ca, bc, t[2]});
      next.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(next);
  }
  return mesh;
}

namespace {

double statusMiB(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1)) / 1024.0;  // kB
  }
  return 0.0;
}

}  // namespace

double residentMiB() { return statusMiB("VmRSS"); }
double peakResidentMiB() { return statusMiB("VmHWM"); }

StallMeter::StallMeter() {
  clock_.start();
  timer_.setInterval(1);
  timer_.setTimerType(Qt::PreciseTimer);
  QObject::connect(&timer_, &QTimer::timeout, this, [this] {
    const qint64 now = clock_.elapsed();
    longest_ = std::max(longest_, now - lastTick_);
    lastTick_ = now;
  });
  timer_.start();
}

void StallMeter::reset() {
  lastTick_ = clock_.elapsed();
  longest_ = 0;
}

double StallMeter::longestMs() const { return double(std::max(longest_, clock_.elapsed() - lastTick_)); }

}  // namespace posemls::bench
