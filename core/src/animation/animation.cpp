// Names of interpolations and channels, and the members of the clip types (ChannelSet,
// HandleTrack, KeyClipboard). Editing is in animation_editing.cpp, sampling in animation_sampling.cpp.

#include "posemls/animation/animation.h"

#include <algorithm>

#include "animation/track_channels.h"

namespace posemls {

using detail::forEachChannel;
using detail::withChannel;

// ---- names -------------------------------------------------------------------------------

const char* interpolationName(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::Constant:
      return "constant";
    case Interpolation::Linear:
      return "linear";
    case Interpolation::Bezier:
      break;
  }
  return "bezier";
}

std::optional<Interpolation> interpolationFromName(std::string_view name) {
  if (name == "constant") return Interpolation::Constant;
  if (name == "linear") return Interpolation::Linear;
  if (name == "bezier") return Interpolation::Bezier;
  return std::nullopt;
}

const char* keyHandleTypeName(KeyHandleType type) {
  switch (type) {
    case KeyHandleType::Aligned:
      return "aligned";
    case KeyHandleType::Free:
      return "free";
    case KeyHandleType::Vector:
      return "vector";
    case KeyHandleType::AutoClamped:
      break;
  }
  return "auto_clamped";
}

std::optional<KeyHandleType> keyHandleTypeFromName(std::string_view name) {
  for (KeyHandleType type : {KeyHandleType::AutoClamped, KeyHandleType::Aligned, KeyHandleType::Free, KeyHandleType::Vector})
    if (name == keyHandleTypeName(type)) return type;
  return std::nullopt;
}

const char* channelName(Channel channel) {
  switch (channel) {
    case Channel::Translation:
      return "translation";
    case Channel::Rotation:
      return "rotation";
    case Channel::Scale:
      break;
  }
  return "scale";
}

// ---- clip types --------------------------------------------------------------------------

bool ChannelSet::contains(Channel channel) const {
  switch (channel) {
    case Channel::Translation:
      return translation;
    case Channel::Rotation:
      return rotation;
    case Channel::Scale:
      break;
  }
  return scale;
}

ChannelSet ChannelSet::only(Channel channel) {
  return ChannelSet{channel == Channel::Translation, channel == Channel::Rotation, channel == Channel::Scale};
}

bool HandleTrack::empty() const { return translation.empty() && rotation.empty() && scale.empty(); }

std::size_t HandleTrack::keyCount(Channel channel) const {
  return withChannel(*this, channel, [](const auto& keys) { return keys.size(); });
}

bool KeyClipboard::empty() const {
  return std::all_of(tracks.begin(), tracks.end(), [](const auto& entry) { return entry.second.empty(); });
}

double KeyClipboard::firstFrame() const {
  double first = 0.0;
  bool any = false;
  for (const auto& [name, track] : tracks)
    forEachChannel(track, [&](const auto& keys, Channel) {
      if (!keys.empty() && (!any || keys.front().frame < first)) {
        first = keys.front().frame;
        any = true;
      }
    });
  return first;
}

}  // namespace posemls
