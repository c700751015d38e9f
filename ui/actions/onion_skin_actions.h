#pragma once
// View > Onion Skin: the toggle and the count and step of the ghosts, kept in step with
// the viewport (a project's view settings set them on open).

class QMenu;
class QObject;

namespace posemls::ui {

class Viewport;

/// Adds "Onion Skin" (onionSkinAction), "Onion Skin Frames" (onionFrames<N>Action: 1, 2,
/// 3, 4 each side) and "Onion Skin Step" (onionStep<N>Action: 1, 2, 5, 10 frames) to `menu`.
void addOnionSkinActions(QMenu* menu, Viewport& viewport, QObject* owner);

}  // namespace posemls::ui
