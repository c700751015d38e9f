#pragma once
// Private to core: generic access to a HandleTrack's three channels (one key type each),
// shared by the clip types (animation.cpp) and key editing (animation_editing.cpp).

#include "posemls/animation/animation.h"

namespace posemls::detail {

/// Calls f(keys) with the channel `channel` of `track` (const or not).
template <class Track, class F>
decltype(auto) withChannel(Track& track, Channel channel, F&& f) {
  switch (channel) {
    case Channel::Translation: return f(track.translation);
    case Channel::Rotation: return f(track.rotation);
    case Channel::Scale: break;
  }
  return f(track.scale);
}

/// Calls f(keys, channel) for each of the three channels of `track`.
template <class Track, class F>
void forEachChannel(Track& track, F&& f) {
  f(track.translation, Channel::Translation);
  f(track.rotation, Channel::Rotation);
  f(track.scale, Channel::Scale);
}

}  // namespace posemls::detail
