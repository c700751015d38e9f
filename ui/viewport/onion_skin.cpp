#include "viewport/onion_skin.h"

#include <algorithm>

namespace posemls::ui {

std::vector<double> OnionSkinCache::ghostFrames(double current, int count, int step, double first, double last) {
  std::vector<double> frames;
  for (int side : {-1, 1}) {
    for (int k = 1; k <= count; ++k) {
      const double frame = current + side * double(k) * double(std::max(step, 1));
      if (frame >= first && frame <= last) frames.push_back(frame);
    }
  }
  return frames;
}

void OnionSkinCache::setSource(GhostSource source) {
  source_ = std::move(source);
  cache_.clear();
}

void OnionSkinCache::invalidate() { cache_.clear(); }

const GhostShape* OnionSkinCache::at(double frame, const std::function<Pose(double)>& sample) {
  if (const auto found = cache_.find(frame); found != cache_.end()) return &found->second;
  if (!source_.pose) return nullptr;
  GhostShape shape;
  shape.positions = source_.pose(sample(frame));
  computeVertexNormals(shape.positions, source_.triangles, shape.normals);
  ++posed_;
  return &cache_.emplace(frame, std::move(shape)).first->second;
}

const GhostShape* OnionSkinCache::cached(double frame) const {
  const auto found = cache_.find(frame);
  return found != cache_.end() ? &found->second : nullptr;
}

void OnionSkinCache::keepOnly(const std::vector<double>& frames) {
  std::erase_if(cache_, [&](const auto& entry) { return std::find(frames.begin(), frames.end(), entry.first) == frames.end(); });
}

}  // namespace posemls::ui
