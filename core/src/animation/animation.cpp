// Names of interpolations and channels, and the members of the clip types (ChannelSet,
// HandleTrack, KeyClipboard). Editing is in animation_editing.cpp, sampling in animation_sampling.cpp.

#include "posemls/animation/animation.h"
#include "posemls/base/enum_names.h"

#include <algorithm>

#include "animation/track_channels.h"

namespace posemls {

using detail::forEachChannel;
using detail::withChannel;

// ---- names -------------------------------------------------------------------------------

namespace {
constexpr EnumName<Interpolation> kInterpolationNames[] = {
    {Interpolation::Bezier, "bezier"}, {Interpolation::Constant, "constant"}, {Interpolation::Linear, "linear"}};
constexpr EnumName<KeyHandleType> kKeyHandleTypeNames[] = {{KeyHandleType::AutoClamped, "auto_clamped"},
                                                           {KeyHandleType::Aligned, "aligned"},
                                                           {KeyHandleType::Free, "free"},
                                                           {KeyHandleType::Vector, "vector"}};
constexpr EnumName<Channel> kChannelNames[] = {
    {Channel::Translation, "translation"}, {Channel::Rotation, "rotation"}, {Channel::Scale, "scale"}};
}  // namespace

const char* interpolationName(Interpolation interpolation) { return enumName(kInterpolationNames, interpolation); }

std::optional<Interpolation> interpolationFromName(std::string_view name) { return enumFromName(kInterpolationNames, name); }

const char* keyHandleTypeName(KeyHandleType type) { return enumName(kKeyHandleTypeNames, type); }

std::optional<KeyHandleType> keyHandleTypeFromName(std::string_view name) { return enumFromName(kKeyHandleTypeNames, name); }

const char* channelName(Channel channel) { return enumName(kChannelNames, channel); }

// ---- clip types --------------------------------------------------------------------------

bool ChannelSet::contains(Channel channel) const {
  switch (channel) {
    case Channel::Translation: return translation;
    case Channel::Rotation: return rotation;
    case Channel::Scale: break;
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
